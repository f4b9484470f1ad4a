// The browser viewer end to end: a real sort-last session (aura-launch -n 2
// --display --http 0, aura-volume as the master) and Debian's headless
// chromium driven by puppeteer-core. The page gets the token typed into its
// form, waits for a frame, drags; the next frames must differ and the
// master's camera must have turned by the drag (0.01 rad per pixel).
// The display's input-to-display latency line must appear when it stops.
// Usage: node viewer.test.mjs BUILD_DIR WORK_DIR. bench/interactive-latency.sh
// runs it larger: AURA_VIEWER_SIZE (96), AURA_VIEWER_SLAVES (2),
// AURA_VIEWER_MODE (binaryswap), AURA_VIEWER_IN_FLIGHT (Server framesInFlight,
// 2), AURA_VIEWER_DRAGS (1, then more drags
// follow the checked one), AURA_VIEWER_VOLUME (the small generated volume).
import { spawn } from "node:child_process";
import { mkdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import puppeteer from "puppeteer-core";

const [buildDir, workDir] = process.argv.slice(2);
const size = process.env.AURA_VIEWER_SIZE || "96";
const slaves = process.env.AURA_VIEWER_SLAVES || "2";
const mode = process.env.AURA_VIEWER_MODE || "binaryswap";
const drags = Number(process.env.AURA_VIEWER_DRAGS || "1");
const inFlight = process.env.AURA_VIEWER_IN_FLIGHT || "2";
const token = "browser-test-" + Math.random().toString(36).slice(2);
const deadline = (ms, what) =>
  new Promise((_, reject) => setTimeout(() => reject(new Error("timed out after " + ms + " ms: " + what)), ms).unref());

// A 24x20x16 volume and a sort-last config, small enough to render fast.
mkdirSync(workDir, { recursive: true });
const voxels = Buffer.alloc(24 * 20 * 16);
for (let z = 0; z < 16; ++z)
  for (let y = 0; y < 20; ++y)
    for (let x = 0; x < 24; ++x) voxels[(z * 20 + y) * 24 + x] = (x * 7 + y * 5 + z * 11) % 256;
writeFileSync(join(workDir, "vol.raw"), voxels);
writeFileSync(join(workDir, "vol.mhd"),
  "ObjectType = Image\nNDims = 3\nDimSize = 24 20 16\nElementType = MET_UCHAR\nElementSpacing = 1 1 1.5\nElementDataFile = vol.raw\n");
writeFileSync(join(workDir, "aura.cfg"), `<Aura>
  <Display width="${size}" height="${size}"/>
  <Server timeoutMs="10000" framesInFlight="${inFlight}"/>
  <Renderer slices="32"/>
  <SortLast mode="${mode}"/>
  <Performance enabled="on" output="${join(workDir, "perf-%s.csv")}"/>
  <Viewport type="remote"><Processor name="transmit"/></Viewport>
  <Viewport type="slave"><Processor name="receive"/><Processor name="forward"/><Processor name="sort_last"/><Processor name="opengl"/><Processor name="send_buffer"/></Viewport>
</Aura>
`);

let output = "";
const launch = spawn(join(buildDir, "apps/aura-launch"),
  ["-n", slaves, "--display", "--http", "0", "--config", join(workDir, "aura.cfg"), "--",
   join(buildDir, "apps/aura-volume"), "--volume", process.env.AURA_VIEWER_VOLUME || join(workDir, "vol.mhd"),
   "--tf", process.env.AURA_VIEWER_VOLUME ? "ct-bone" : "grayscale",
   "--frames", "1000000", "--eye", "0", "-3.6", "1", "--print-camera", "--quiet"],
  { env: { ...process.env, AURA_TOKEN: token }, stdio: ["ignore", "pipe", "pipe"] });
launch.stdout.on("data", (d) => { output += d; });
launch.stderr.on("data", (d) => { output += d; });
const exited = new Promise((resolve) => launch.on("exit", (code, signal) => resolve({ code, signal })));

function waitForOutput(pattern, ms, what) {
  return Promise.race([deadline(ms, what), new Promise((resolve) => {
    const check = () => { const m = output.match(pattern); if (m) resolve(m); else setTimeout(check, 50); };
    check();
  })]);
}

let browser;
let failed = false;
try {
  const url = (await waitForOutput(/viewer on (http:\/\/\S+)/, 30000, "the display's viewer line"))[1];
  browser = await puppeteer.launch({
    executablePath: process.env.AURA_CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
    timeout: 30000,
  });
  const page = await browser.newPage();
  await page.goto(url, { timeout: 15000 });
  if (page.url().includes(token)) throw new Error("the token is in the page's URL");
  await page.type("#token", token);
  await page.click("#connect");
  await page.waitForFunction(() => window.aura.role === "steer" && window.aura.frames > 2, { timeout: 20000 });
  const pixels = () => page.evaluate(() => document.getElementById("view").toDataURL("image/png"));
  const before = await pixels();
  const frameBefore = await page.evaluate(() => window.aura.frame);

  // Drag 40 pixels right across the middle of the canvas.
  const box = await (await page.$("#view")).boundingBox();
  const x = box.x + box.width / 2, y = box.y + box.height / 2;
  await page.mouse.move(x - 20, y);
  await page.mouse.down();
  await page.mouse.move(x + 20, y, { steps: 8 });
  await page.mouse.up();

  // The master's camera: the eye (0, -3.6, 1) turned by -0.4 rad about z.
  const expected = [3.6 * Math.sin(-0.4), -3.6 * Math.cos(-0.4), 1];
  const close = (m) => m.slice(2, 5).every((v, i) => Math.abs(Number(v) - expected[i]) < 1e-3);
  const cameraLine = /camera: frame (\d+) eye (\S+) (\S+) (\S+)\n/g;
  const moved = await Promise.race([deadline(20000, "the master's camera at " + expected.join(" ")), new Promise((resolve) => {
    const check = () => {
      const all = [...output.matchAll(cameraLine)];
      const last = all.length ? all[all.length - 1] : null;
      if (last && close(last)) resolve(last);
      else setTimeout(check, 50);
    };
    check();
  })]);
  const frameMoved = Number(moved[1]);
  await page.waitForFunction((f) => window.aura.frame > f, { timeout: 20000 }, frameMoved);
  const after = await pixels();
  if (after === before) throw new Error("the frames after the drag look like frame " + frameBefore);
  // More drags for the latency figures (the bench), each a second long.
  for (let i = 1; i < drags; ++i) {
    await page.mouse.move(x - 20, y);
    await page.mouse.down();
    for (let s = 0; s < 20; ++s) {
      await page.mouse.move(x - 20 + 2 * s, y + (i % 2 ? s : -s));
      await new Promise((r) => setTimeout(r, 50));
    }
    await page.mouse.up();
  }
  console.log("browser viewer: frame " + frameBefore + " before the drag, camera " + moved.slice(2, 5).join(" ") +
              " from frame " + frameMoved + ", shown changed in frame " + (await page.evaluate(() => window.aura.frame)));
} catch (e) {
  failed = true;
  console.error("browser viewer test failed: " + e.message + "\n--- session output ---\n" + output);
} finally {
  if (browser) await browser.close().catch(() => {});
  launch.kill("SIGTERM");
  await Promise.race([exited, deadline(15000, "aura-launch to stop").catch(() => launch.kill("SIGKILL"))]);
}
const latency = output.match(/aura-display: input-to-display latency over \d+ events: median \S+ ms, p95 \S+ ms; the \d+ frames that applied them: median \S+ ms/);
if (latency) console.log(latency[0]);
else if (!failed) {
  failed = true;
  console.error("the display reported no input-to-display latency\n--- session output ---\n" + output);
}
if (output.includes(token)) {
  failed = true;
  console.error("the token appears in the session's output");
}
process.exit(failed ? 1 : 0);
