// Error values of the pack reader: the error categories of limner/result.h (Errc, generated into
// contract.ts) that a reader of SPEC.md can produce, and the one-line messages that name the field
// or section and the byte.
import { EXIT_CODE_OF, Errc, type ErrcName } from './contract';

export type ErrorCode = Extract<
  ErrcName,
  'not_a_pack' | 'truncated' | 'corrupt' | 'checksum_mismatch' | 'unsupported_version' | 'unsupported_feature' |
  'out_of_memory' | 'not_found'
>;

export class PackError extends Error {
  readonly code: ErrorCode;
  constructor(code: ErrorCode, message: string) {
    super(message);
    this.name = 'PackError';
    this.code = code;
  }
  /** The value of limner_status / limner::Errc, as the C API reports it. */
  get status(): number {
    return Errc[this.code];
  }
  /** What limner-play exits with for this error (README.md "Exit codes"). */
  get exitCode(): number {
    return EXIT_CODE_OF[this.code];
  }
}

export function corrupt(message: string): PackError {
  return new PackError('corrupt', message);
}
