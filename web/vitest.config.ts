// The reader tests run in Node (no DOM); the sweeps and the brain pack take a few seconds each.
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: { environment: 'node', testTimeout: 60_000, hookTimeout: 60_000 },
});
