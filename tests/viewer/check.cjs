// Loads the viewer in headless Chromium (playwright-core) and prints what it found as one JSON
// object; tests/viewer.rs asserts on it. Usage: node check.cjs URL SCREENSHOT.png
const { chromium } = require('playwright-core');
const fs = require('fs');
const path = require('path');

// CFPLAN_CHROMIUM, or the first Chromium-like browser on PATH.
function browserPath() {
  if (process.env.CFPLAN_CHROMIUM) return process.env.CFPLAN_CHROMIUM;
  for (const dir of (process.env.PATH || '').split(path.delimiter)) {
    for (const name of ['chromium', 'chromium-browser', 'google-chrome', 'chrome']) {
      const candidate = path.join(dir, name);
      if (fs.existsSync(candidate)) return candidate;
    }
  }
  throw new Error('no Chromium found: install Debian\'s chromium or set CFPLAN_CHROMIUM');
}

(async () => {
  const [url, screenshot] = process.argv.slice(2);
  const browser = await chromium.launch({
    executablePath: browserPath(),
    // WebGL without a GPU: SwiftShader, as on a CI machine.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 1300, height: 1900 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page: ${e}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(url);
  await page.waitForFunction(() => window.cfplanViewer && window.cfplanViewer.ready, null, { timeout: 60000 });
  const found = await page.evaluate(() => {
    // The pixels of a canvas, whatever its context: drawn onto a 2D canvas and sampled.
    const pixels = (id) => {
      const src = document.getElementById(id);
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      const bg = [d[0], d[1], d[2]];
      const colours = new Set();
      let samples = 0;
      let differing = 0;
      for (let i = 0; i < d.length; i += 4 * 5) {
        samples++;
        colours.add(((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3));
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) differing++;
      }
      return { colours: colours.size, differing_fraction: differing / samples };
    };
    const v = window.cfplanViewer;
    return {
      state: v,
      scene: pixels('scene'),
      wrench_plot: document.getElementById('execution-panel').hidden ? null : pixels('wrench-plot'),
      timeline: [...document.querySelectorAll('#timeline li')].map((li) => ({
        cf_index: Number(li.dataset.cfIndex),
        text: li.textContent,
      })),
      graph_nodes: document.querySelectorAll('#graph circle').length,
      graph_path_nodes: document.querySelectorAll('#graph circle.path').length,
      error_panel: document.getElementById('error').hidden ? null : document.getElementById('error').textContent,
    };
  });
  await page.screenshot({ path: screenshot, fullPage: true });
  await browser.close();
  console.log(JSON.stringify({ ...found, errors }));
})().catch((e) => {
  console.error(e);
  process.exit(2);
});
