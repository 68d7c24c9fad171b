// Opens an HTML page in headless Chromium (npm `playwright-core`, found
// through NODE_PATH, driving the browser at $CHROMIUM or /usr/bin/chromium)
// and prints what a person would notice, as JSON:
// {"broken": [image sources that did not load], "errors": [console errors
// and uncaught exceptions], "viewer": whether a <model-viewer> loaded its model}.
// Saves a screenshot of the page, and one of SELECTOR's first element.
// Usage: node check_page.js PAGE.html PAGE.png [SELECTOR ELEMENT.png]
// Exit status 0 when the page was checked, 2 when playwright-core or the
// browser is missing, 1 on any other failure.
let chromium;
try {
    chromium = require("playwright-core").chromium;
} catch (e) {
    console.error("playwright-core not found (npm install playwright-core; NODE_PATH=<folder>/node_modules)");
    process.exit(2);
}
const fs = require("fs");
const path = require("path");
const [page_file, shot, selector, element_shot] = process.argv.slice(2);
const exe = process.env.CHROMIUM || "/usr/bin/chromium";
if (!fs.existsSync(exe)) {
    console.error(`no browser at ${exe} (apt-get install chromium, or set CHROMIUM)`);
    process.exit(2);
}

(async () => {
    const browser = await chromium.launch({
        executablePath: exe,
        args: ["--no-sandbox", "--allow-file-access-from-files", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
    });
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto("file://" + path.resolve(page_file), { waitUntil: "load" });
    // Lazy images load once scrolled to; the page is short enough to take whole.
    await page.evaluate(() => document.querySelectorAll("img").forEach((i) => (i.loading = "eager")));
    await page.waitForFunction(() => [...document.images].every((i) => i.complete), null, { timeout: 20000 });
    const broken = await page.evaluate(() => [...document.images].filter((i) => i.naturalWidth === 0).map((i) => i.getAttribute("src")));
    let viewer = false;
    if (await page.$("model-viewer")) {
        viewer = await page.evaluate(
            () => new Promise((done) => {
                const mv = document.querySelector("model-viewer");
                mv.scrollIntoView();
                if (mv.loaded) return done(true);
                mv.addEventListener("load", () => done(true));
                mv.addEventListener("error", () => done(false));
                setTimeout(() => done(false), 20000);
            })
        );
        await page.waitForTimeout(1500);
    }
    await page.screenshot({ path: shot, fullPage: true });
    if (selector) {
        const el = await page.$(selector);
        if (el) await el.screenshot({ path: element_shot });
    }
    console.log(JSON.stringify({ broken, errors, viewer }));
    await browser.close();
})().catch((e) => {
    console.error(String(e));
    process.exit(1);
});
