#!/usr/bin/env node
// The demo's performance page (www/bench/) in headless Chromium: our
// update-and-draw against the same mesh as three.js morph targets, at the
// default and a dense mesh resolution. Prints the page's lines.
//
//   node tools/bench-demo.mjs [webgpu|webgl2] [gpu|cpu]     (after tools/build.py)
import { UNTHROTTLED, DEMO_MOUNTS, browser, serve } from '../tests/browser/harness.mjs';

const backend = process.argv[2] ?? 'auto';
const path = process.argv[3] ?? 'gpu';
const server = await serve(DEMO_MOUNTS);
const chrome = await browser(UNTHROTTLED);
try {
  const page = await chrome.page();
  await page.goto(`${server.url}/bench/?backend=${backend}&path=${path}`);
  await page.waitForSelector('body[data-done]', { timeout: 1_200_000 });
  for (const line of await page.evaluate(() => window.benchLines)) console.log(line);
  if (page.problems.length) console.error(`bench-demo: console problems: ${page.problems.join('; ')}`);
} finally {
  await chrome.close();
  await server.close();
}
