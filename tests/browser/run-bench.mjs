// Opens www/bench.html (BENCH_URL) in headless Chromium and prints the JSON
// it writes into #result (used by `./build.sh bench`).
import { launch } from './helpers.mjs';

const url = process.env.BENCH_URL || 'http://127.0.0.1:8080/bench.html';
const browser = await launch();
try {
  const page = await (await browser.newContext({ viewport: { width: 1400, height: 1000 } })).newPage();
  page.on('pageerror', (e) => console.error('bench page error:', e.message));
  await page.goto(url);
  await page.waitForSelector('#result[data-done="1"]', { timeout: 600000, state: 'attached' });
  const text = await page.textContent('#result');
  const json = JSON.parse(text);
  if (json.error) throw new Error(json.error);
  console.log(JSON.stringify(json, null, 2));
} finally {
  await browser.close();
}
