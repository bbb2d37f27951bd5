// Builds the player into web/dist: index.html plus hashed assets, every byte local (no CDN).
// The GLSL comes from ../shaders at build time (imported with ?raw), so the browser runs the
// same shader sources as limner-play.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',  // relative asset paths: dist/ works from any folder of any static server
  server: { fs: { allow: ['..'] } },
  build: { outDir: 'dist', emptyOutDir: true, target: 'es2022', assetsInlineLimit: 0, chunkSizeWarningLimit: 1024 },
});
