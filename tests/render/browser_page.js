// A report.html opened in headless Chromium (Debian's, through playwright-core), as both
// browser checks use it: the page, and the console errors, page errors and every request that
// is not the page itself, collected while it is open.
const { chromium } = require('playwright-core');

async function openReport(report) {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = await browser.newPage({ viewport: { width: 1300, height: 900 } });
  const consoleErrors = [], pageErrors = [], requests = [];
  page.on('console', m => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', e => pageErrors.push(String(e)));
  const url = 'file://' + report;
  page.on('request', r => { if (r.url() !== url) requests.push(r.url()); });
  await page.goto(url, { waitUntil: 'load' });
  return { browser, page, consoleErrors, pageErrors, requests };
}

module.exports = { openReport };
