// Playwright drives Debian's chromium (no browser download). ctest runs `npx playwright test`
// here with HBVP_CLI (the hbvp binary), HBVP_DATA_DIR and HBVP_OUT_DIR (screenshots) set.
const { defineConfig } = require('@playwright/test');

module.exports = defineConfig({
  testDir: '.',
  timeout: 60000,
  workers: 1,
  reporter: [['list']],
  outputDir: process.env.HBVP_OUT_DIR ? `${process.env.HBVP_OUT_DIR}/playwright` : 'test-results',
  use: {
    browserName: 'chromium',
    headless: true,
    viewport: { width: 1200, height: 800 },
    launchOptions: {
      executablePath: process.env.HBVP_CHROMIUM || '/usr/bin/chromium',
      args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
    },
  },
});
