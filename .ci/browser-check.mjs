// Load compound view pages in headless Chromium (through playwright-core and
// the Chrome DevTools protocol) and check them: no console errors, no network
// requests, the animation advances when played, the slider moves the machine
// (pixels differ), curves and the metrics table are present, screenshots at
// t = 0 and mid-run are not blank. Measures the frame rate while playing.
//
// usage: node .ci/browser-check.mjs SCREEN_DIR PAGE.html [PAGE.html ...]
// Exit status 1 if any check fails. Called by .ci/browser.sh.
import { createRequire } from "node:module";
import { mkdtempSync, mkdirSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { basename, dirname, join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const require = createRequire(join(process.env.PLAYWRIGHT_DIR || process.cwd(), "package.json"));
const { chromium } = require("playwright-core");

const [screens, ...pages] = process.argv.slice(2);
if (!screens || pages.length === 0) {
  console.error("usage: node browser-check.mjs SCREEN_DIR PAGE.html [PAGE.html ...]");
  process.exit(2);
}
mkdirSync(screens, { recursive: true });

const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync"];
const profile = mkdtempSync(join(tmpdir(), "compound-view-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: FLAGS,
  viewport: { width: 1400, height: 900 },
});

let failed = 0;
const check = (page, what, ok, detail = "") => {
  console.log(`${ok ? "ok  " : "FAIL"} ${page}: ${what}${detail ? " (" + detail + ")" : ""}`);
  if (!ok) failed++;
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

for (const file of pages) {
  const url = pathToFileURL(resolve(file)).href;
  const name = basename(dirname(resolve(file))) + (basename(file) === "view.html" ? "" : "_" + basename(file, ".html"));
  const page = await context.newPage();
  const errors = [], requests = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => { if (r.url() !== url) requests.push(r.url()); });
  await page.goto(url);
  await page.waitForFunction(() => window.__view && window.__view.ready, null, { timeout: 20000 });
  const info = await page.evaluate(() => ({ tmin: __view.tmin, tmax: __view.tmax, runs: __view.runs, planar: __view.planar }));
  const mid = (info.tmin + info.tmax) / 2;

  // Curves and tables.
  const charts = await page.evaluate(() => document.querySelectorAll("#charts .chart canvas").length);
  check(name, "curves present", charts > 0, `${charts} charts`);
  const rows = await page.evaluate(() => document.querySelectorAll("#metrics tr").length);
  check(name, "metrics table present", rows >= 2, `${rows - 1} rows`);

  // Screenshots at t = 0 and mid-run; non-blank.
  await page.evaluate((t) => __view.setTime(t), info.tmin);
  const ink0 = await page.evaluate(() => __view.inkedPixels());
  await page.locator("#scene").screenshot({ path: join(screens, `${name}_t0.png`) });
  check(name, "machine drawn at t = 0", ink0 > 2000, `${ink0} inked pixels`);

  // The slider moves the machine: drive the real input element.
  const pix0 = await page.evaluate(() => document.getElementById("scene").toDataURL());
  await page.evaluate((frac) => {
    const s = document.getElementById("slider");
    s.value = String(Math.round(frac * Number(s.max)));
    s.dispatchEvent(new Event("input", { bubbles: true }));
  }, (mid - info.tmin) / ((info.tmax - info.tmin) || 1));
  await sleep(200);
  const tSlider = await page.evaluate(() => __view.time());
  const diff = await page.evaluate(async (a) => {
    const load = (src) => new Promise((ok) => { const i = new Image(); i.onload = () => ok(i); i.src = src; });
    const c = document.getElementById("scene");
    const A = await load(a), B = await load(c.toDataURL());
    const w = c.width, h = c.height, g = new OffscreenCanvas(w, h).getContext("2d");
    g.drawImage(A, 0, 0); const da = g.getImageData(0, 0, w, h).data;
    g.clearRect(0, 0, w, h); g.drawImage(B, 0, 0); const db = g.getImageData(0, 0, w, h).data;
    let n = 0;
    for (let i = 0; i < da.length; i += 4) if (Math.abs(da[i] - db[i]) + Math.abs(da[i + 1] - db[i + 1]) + Math.abs(da[i + 2] - db[i + 2]) > 30) n++;
    return n;
  }, pix0);
  check(name, "slider moves the machine", Math.abs(tSlider - mid) < 0.05 * (info.tmax - info.tmin) + 1e-9 && diff > 200,
    `t = ${tSlider.toFixed(3)} s, ${diff} pixels differ`);
  const inkMid = await page.evaluate(() => __view.inkedPixels());
  await page.locator("#scene").screenshot({ path: join(screens, `${name}_mid.png`) });
  await page.screenshot({ path: join(screens, `${name}_page.png`) });
  check(name, "machine drawn mid-run", inkMid > 2000, `${inkMid} inked pixels`);

  // Play: time advances; frame rate while playing (reported, not asserted).
  await page.evaluate((t) => { __view.setTime(t); __view.setSpeed(0.25); }, info.tmin);
  const r0 = await page.evaluate(() => __view.rendered());
  await page.click("#play");
  await sleep(2000);
  const [t1, r1, fps] = await page.evaluate(() => [__view.time(), __view.rendered(), __view.fps()]);
  await page.click("#play");
  const rate = (r1 - r0) / 2;
  check(name, "animation advances when played", t1 > info.tmin + 0.1 && r1 > r0, `t = ${t1.toFixed(3)} s after 2 s at speed 0.25`);
  console.log(`info ${name}: ${rate.toFixed(1)} scene frames/s while playing, rAF ${fps.toFixed(1)}/s, ${info.runs} run(s), ${info.planar ? "2D" : "3D"}`);

  // Hover over a chart gives values with units.
  const box = await page.locator("#charts .chart canvas").first().boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  const tip = await page.evaluate(() => document.getElementById("tip").textContent);
  check(name, "hover shows values with units", /t = .* s/.test(tip) && tip.split("\n").length > 1, tip.replace(/\n/g, " | ").slice(0, 120));

  check(name, "no console errors", errors.length === 0, errors.join(" | ").slice(0, 300));
  check(name, "no network requests", requests.length === 0, requests.join(" ").slice(0, 300));
  await page.close();
}
await context.close();
rmSync(profile, { recursive: true, force: true });
console.log(failed ? `${failed} check(s) failed` : "all browser checks passed");
process.exit(failed ? 1 : 0);
