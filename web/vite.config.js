import { defineConfig } from 'vite';

// Relative asset paths, so the dashboard works wherever the daemon mounts it.
// `npm run dev` proxies the API to a daemon on ALA_API (default http://127.0.0.1:8080).
const api = process.env.ALA_API || 'http://127.0.0.1:8080';

export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 200 },
  server: { proxy: { '/api': api, '/livez': api, '/readyz': api } },
});
