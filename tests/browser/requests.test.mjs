// One round trip per request, validated once, in Rust: every message the
// page sends a solver is counted (the client's `post`, by kind), and so are
// the input objects the solver converts (wasm `validations()`, reported
// with every result): each message is validated exactly once, as part of
// its work, and no message is a separate check. A curve request is one
// message per worker (its share of the periods), a refused one too, and
// its error names the parameter and its range, from the work request
// itself. The solver reports its caches: a mass change hits the fluid
// cache, a draft change misses it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, idle, setSlider, setNumber } from './helpers.mjs';

const env = useBrowser();

/** Opens `url`, waits until every view has settled, and starts counting the client's messages. */
async function counted(url) {
  const r = await open(env.browser, url);
  await settledAll(r.page);
  await r.page.evaluate(() => {
    const c = tlpDebug.client;
    window.sent = [];
    window.asked = [];
    const post = c.post;
    c.post = (k, msg) => { window.sent.push(msg.kind || 'curve'); post(k, msg); };
    const request = c.request.bind(c);
    c.request = (req, opts) => { window.asked.push(req.kind || 'curve'); return request(req, opts); };
  });
  return r;
}

async function settledAll(page) {
  await idle(page);
  await page.evaluate(async () => {
    await window.tlpSea?.settled();
    await window.tlpViews?.settled();
    await tlpDebug.idle();
  });
}

const snapshot = (page) => page.evaluate(() => ({
  validations: tlpDebug.client.validations,
  messages: tlpDebug.client.messages,
  sent: window.sent.slice(),
  asked: window.asked.slice(),
  workers: tlpDebug.client.count,
  fluid: tlpDebug.client.fluid_solves,
  cache: tlpDebug.lastCache,
  error: tlpDebug.error,
}));

test('worker pool: one validation per message, one message per worker per curve, no check message', async () => {
  const { page, context, problems } = await counted(`${env.server.url}#points=40`);
  const a = await snapshot(page);
  await setSlider(page, 'mass', 1100);
  await settledAll(page);
  const b = await snapshot(page);
  const sent = b.sent.slice(a.sent.length);
  const messages = b.messages - a.messages;
  const validations = b.validations - a.validations;
  console.log(`mass step: ${b.asked.length - a.asked.length} requests (${b.asked.slice(a.asked.length).join(', ')}), ${messages} messages (${sent.join(', ')}), ${validations} validations, ${b.workers} workers`);
  assert.ok(!sent.includes('validate'), 'no separate check message');
  assert.equal(validations, messages, 'each message validated exactly once');
  const curves = b.asked.slice(a.asked.length).filter((k) => k === 'curve').length;
  assert.equal(curves, 1, 'one curve request for one slider step');
  assert.equal(sent.filter((k) => k === 'curve').length, b.workers, 'the curve request: one message per worker');
  assert.equal(b.cache.fluid, 'hit', 'a mass change solves no fluid problem (the solver says so)');
  assert.equal(b.fluid, a.fluid);
  await setSlider(page, 'draft', 2.2);
  await settledAll(page);
  const c = await snapshot(page);
  assert.equal(c.cache.fluid, 'miss', 'a draft change solves the fluid problem');
  assert.ok(c.fluid > b.fluid);
  assert.equal(c.validations - b.validations, c.messages - b.messages);
  assert.deepEqual(problems, []);
  await context.close();
});

test('a refused request: one message per worker, validated once there, the named error with its range', async () => {
  const { page, context, problems } = await counted(`${env.server.url}#points=40`);
  await page.click('#more summary');
  const a = await snapshot(page);
  await setNumber(page, 'points', 100000000);
  const b = await snapshot(page);
  const sent = b.sent.slice(a.sent.length);
  console.log(`refused: ${sent.length} messages (${sent.join(', ')}), ${b.validations - a.validations} validations; error ${JSON.stringify(b.error)}`);
  assert.equal(b.error?.parameter, 'points');
  assert.match(b.error.message, /10000/);
  assert.ok(b.error.range, 'the valid range as data');
  assert.deepEqual(sent, new Array(b.workers).fill('curve'), 'the work request itself, no check before it');
  assert.equal(b.validations - a.validations, sent.length);
  assert.equal(b.fluid, a.fluid, 'no fluid solve');
  assert.match(await page.locator('.param[data-key=points] .msg').textContent(), /points/);
  assert.deepEqual(problems, []);
  await context.close();
});

test('main thread (?direct): exactly one validation per request', async () => {
  const { page, context, problems } = await counted(`${env.server.url}?direct#points=40`);
  const a = await snapshot(page);
  for (const m of [1100, 1200, 1300]) await setSlider(page, 'mass', m);
  await settledAll(page);
  const b = await snapshot(page);
  const requests = b.asked.length - a.asked.length;
  const validations = b.validations - a.validations;
  console.log(`?direct: ${requests} requests (${b.asked.slice(a.asked.length).join(', ')}), ${validations} validations`);
  assert.ok(requests >= 3);
  assert.equal(b.messages - a.messages, requests, 'one message per request');
  assert.equal(validations, requests, 'one validation per request');
  assert.deepEqual(problems, []);
  await context.close();
});
