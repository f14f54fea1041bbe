// Loads a report.html in headless Chromium (Debian's, through playwright-core), and reports
// as JSON: console errors, page errors, every request that is not the page itself, whether a
// click on a sortable table's header sorted its rows, and a screenshot; with SHOTS (JSON
// {selector: png}), a screenshot of the first element each selector finds (a figure), and
// per selector whether it was found and its size on the page.
// Usage: node browser_check.js REPORT.html SCREENSHOT.png TABLE_ID COLUMN_INDEX [SHOTS]
const { openReport } = require('./browser_page');

(async () => {
  const [report, shot, tableId, column, shotsJson] = process.argv.slice(2);
  const { browser, page, consoleErrors, pageErrors, requests } = await openReport(report);
  const col = Number(column);
  const values = () => page.$$eval(`#${tableId} tbody tr`, (rows, c) =>
      rows.map(r => r.cells[c].textContent.trim()), col);
  const before = await values();
  await page.click(`#${tableId} thead th:nth-child(${col + 1})`);
  const ascending = await values();
  await page.click(`#${tableId} thead th:nth-child(${col + 1})`);
  const descending = await values();
  await page.screenshot({ path: shot, fullPage: false });
  const svgs = await page.$$eval('svg', s => s.length);
  const elements = {};
  for (const [selector, png] of Object.entries(JSON.parse(shotsJson || '{}'))) {
    const el = await page.$(selector);
    if (!el) { elements[selector] = null; continue; }
    await el.scrollIntoViewIfNeeded();
    await el.screenshot({ path: png });
    const box = await el.boundingBox();
    elements[selector] = { width: box.width, height: box.height };
  }
  await browser.close();
  console.log(JSON.stringify({ consoleErrors, pageErrors, requests, before, ascending,
                               descending, svgs, elements }));
})().catch(e => { console.error(e); process.exit(1); });
