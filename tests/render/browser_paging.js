// Loads a sweep's report.html in headless Chromium (Debian's, through playwright-core) and
// pages, filters and sorts its cell table; reports as JSON what each step shows: the rows
// (their data-i, the cell's index in aggregate.csv), the pager's text, the pictures in the
// table, the links of the first row, console and page errors, and every request that is not
// the page itself. Usage: node browser_paging.js REPORT.html SCREENSHOT.png FILTER_TEXT
const { openReport } = require('./browser_page');

(async () => {
  const [report, shot, filterText] = process.argv.slice(2);
  const { browser, page, consoleErrors, pageErrors, requests } = await openReport(report);
  const state = async () => ({
    rows: await page.$$eval('#cells tbody tr', rs => rs.map(r => Number(r.getAttribute('data-i')))),
    info: await page.$eval('#cells-info', e => e.textContent),
    svgs: await page.$$eval('#cells svg', s => s.length),
    links: await page.$$eval('#cells tbody tr:first-child a', as => as.map(a => a.getAttribute('href'))),
  });
  const out = { steps: {} };
  out.steps.first = await state();
  await page.click('#cells-next');
  out.steps.next = await state();
  await page.click('#cells-last');
  out.steps.last = await state();
  await page.click('#cells-first');
  out.steps.back = await state();
  await page.fill('#cells-filter', filterText);
  out.steps.filtered = await state();
  await page.fill('#cells-filter', '');
  await page.click('#cells thead th:nth-child(8)');  // best_escape_energy, ascending
  out.steps.ascending = await state();
  await page.click('#cells thead th:nth-child(8)');  // and descending
  out.steps.descending = await state();
  await page.click('#cells-next');
  out.steps.descendingNext = await state();
  await page.screenshot({ path: shot, fullPage: false });
  await browser.close();
  Object.assign(out, { consoleErrors, pageErrors, requests });
  console.log(JSON.stringify(out));
})().catch(e => { console.error(e); process.exit(1); });
