// Updates the screenshots kept in docs/ (README.md, docs/page.md show them),
// on purpose: `./build.sh screenshots` (the tests write theirs to
// test-output/ only, so a test run leaves the repository unchanged).
//
//   docs/scene.png      1280x720, base case, the scene at T ≈ 9 s with both solutions
//   docs/projector.png  1280x720, projector mode
//   docs/phone.png      390x844, the top of the page
//   docs/sea.png        1280x720, the sea-state view
//
// Needs the built page in www/ (./build.sh) and Chromium (CHROMIUM, default
// /usr/bin/chromium). Exits non-zero, naming the image, if a page shows a
// console error or the solver reports one.
import { join } from 'node:path';
import { serve, launch, open, idle, ROOT } from './helpers.mjs';

const DOCS = join(ROOT, 'docs');

async function scenePage(browser, url, viewport) {
  const r = await open(browser, url, { viewport });
  await r.page.evaluate(() => tlpDebug.scene.settled());
  await r.page.evaluate(() => tlpDebug.scene.drawAt(0.8));
  return r;
}

const SHOTS = [
  ['scene.png', async (browser, base) => {
    const r = await scenePage(browser, `${base}#at=9`, { width: 1280, height: 720 });
    await r.page.selectOption('#scene-show', 'both');
    await r.page.evaluate(() => tlpDebug.scene.drawAt(0.8));
    return r;
  }],
  ['projector.png', (browser, base) => scenePage(browser, `${base}?projector`, { width: 1280, height: 720 })],
  ['phone.png', (browser, base) => scenePage(browser, base, { width: 390, height: 844 })],
  ['sea.png', async (browser, base) => {
    const r = await open(browser, `${base}#points=40`, { viewport: { width: 1280, height: 720 } });
    await r.page.evaluate(() => window.tlpSea.settled());
    await idle(r.page);
    await r.page.locator('#view-sea').scrollIntoViewIfNeeded();
    return r;
  }],
];

const server = await serve();
const browser = await launch();
let failed = 0;
try {
  for (const [name, make] of SHOTS) {
    const r = await make(browser, server.url);
    const error = await r.page.evaluate(() => tlpDebug.error);
    if (r.problems.length || error) {
      console.error(`${name}: not written: ${[...r.problems, error && error.message].filter(Boolean).join('; ')}`);
      failed += 1;
    } else {
      await r.page.screenshot({ path: join(DOCS, name) });
      console.log(`docs/${name}`);
    }
    await r.context.close();
  }
} finally {
  await browser.close();
  await server.close();
}
process.exit(failed ? 1 : 0);
