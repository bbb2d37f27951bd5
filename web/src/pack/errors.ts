// Error values of the pack reader: the error categories of limner/result.h (Errc) that a reader
// of SPEC.md can produce, and the one-line messages that name the field or section and the byte.
export type ErrorCode =
  | 'not_a_pack'
  | 'truncated'
  | 'corrupt'
  | 'checksum_mismatch'
  | 'unsupported_version'
  | 'unsupported_feature'
  | 'out_of_memory'
  | 'not_found';

export class PackError extends Error {
  readonly code: ErrorCode;
  constructor(code: ErrorCode, message: string) {
    super(message);
    this.name = 'PackError';
    this.code = code;
  }
}

export function corrupt(message: string): PackError {
  return new PackError('corrupt', message);
}
