// Writes one self-contained HTML file from www/ (used by `./build.sh dist`):
// every ES module is wrapped in a function scope and concatenated (a tiny
// bundler for the import/export forms this page and wasm-bindgen use), the
// worker becomes a Blob-URL module worker, the wasm is base64-inlined and
// the CSS inlined, so the file works opened from disk (file://).
//
//   node www/tools/inline.mjs <wwwDir> <out.html>
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, normalize, relative } from 'node:path';

const [wwwDir, outFile] = process.argv.slice(2);
if (!wwwDir || !outFile) {
  console.error('usage: node inline.mjs <wwwDir> <out.html>');
  process.exit(2);
}

const IDENT = '[A-Za-z_$][\\w$]*';

function parseSpecifiers(spec) {
  // "X, { a, b as c }" | "{ a }" | "X" -> [[imported, local], ...]
  const out = [];
  const m = /^\s*(?:([A-Za-z_$][\w$]*)\s*,?\s*)?(?:\{([^}]*)\})?\s*$/.exec(spec);
  if (!m) throw new Error(`unsupported import: ${spec}`);
  if (m[1]) out.push(['default', m[1]]);
  if (m[2]) {
    for (const part of m[2].split(',').map((s) => s.trim()).filter(Boolean)) {
      const [a, b] = part.split(/\s+as\s+/);
      out.push([a, b || a]);
    }
  }
  return out;
}

function bundle(entry) {
  const order = [];
  const seen = new Set();
  const mods = new Map();
  function visit(file) {
    const key = relative(wwwDir, file);
    if (seen.has(key)) return;
    seen.add(key);
    let src = readFileSync(file, 'utf8');
    const exports = [];
    src = src.replace(/^import\s+([\s\S]+?)\s+from\s+'([^']+)';?[ \t]*$/gm, (_, spec, path) => {
      const dep = normalize(join(dirname(file), path));
      visit(dep);
      const depKey = relative(wwwDir, dep);
      const binds = parseSpecifiers(spec).map(([imp, local]) => (imp === local ? imp : `${imp}: ${local}`));
      return `const { ${binds.join(', ')} } = __m[${JSON.stringify(depKey)}];`;
    });
    if (/^\s*import\s/m.test(src)) throw new Error(`${key}: an import form the inliner does not handle`);
    src = src.replace(new RegExp(`^export\\s+((?:async\\s+)?function\\*?|class|const|let|var)\\s+(${IDENT})`, 'gm'), (_, kw, name) => {
      exports.push([name, name]);
      return `${kw} ${name}`;
    });
    src = src.replace(/^export\s*\{([^}]*)\};?[ \t]*$/gm, (_, list) => {
      for (const part of list.split(',').map((s) => s.trim()).filter(Boolean)) {
        const [a, b] = part.split(/\s+as\s+/);
        exports.push([a, b || a]);
      }
      return '';
    });
    src = src.replace(new RegExp(`^export\\s+default\\s+(${IDENT});?[ \\t]*$`, 'gm'), (_, name) => {
      exports.push([name, 'default']);
      return '';
    });
    if (/^\s*export\s/m.test(src)) throw new Error(`${key}: an export form the inliner does not handle`);
    // typeof: an `export` matched inside a comment names nothing.
    const ret = exports.map(([local, exp]) => `${JSON.stringify(exp)}: typeof ${local} === 'undefined' ? undefined : ${local}`).join(', ');
    mods.set(key, `__m[${JSON.stringify(key)}] = (() => {\n${src}\nreturn { ${ret} };\n})();\n`);
    order.push(key);
  }
  visit(join(wwwDir, entry));
  return 'const __m = {};\n' + order.map((k) => `// ---- ${k}\n${mods.get(k)}`).join('\n');
}

const scriptSafe = (s) => s.replace(/<\/(script)/gi, '<\\/$1').replace(/<!--/g, '<\\!--');

const appSrc = bundle('main.js');
// A classic worker (module workers from a blob: URL do not start on file://
// pages): no import.meta there; the wasm bytes are posted, so the default
// wasm URL of the glue is never used.
const workerSrc = bundle('worker.js').replace(/import\.meta\.url/g, 'self.location.href');
const wasm = readFileSync(join(wwwDir, 'pkg/tlp_surge_bg.wasm')).toString('base64');
const STYLES = ['vendor/uPlot.min.css', 'style.css', 'views.css', 'print.css'];
const css = STYLES.map((f) => readFileSync(join(wwwDir, f), 'utf8')).join('\n');

const boot = `
(() => {
  const B64 = ${JSON.stringify(wasm)};
  const WORKER = ${scriptSafe(JSON.stringify(workerSrc))};
  let bytes = null;
  let workerUrl = null;
  globalThis.__TLP_DIST = {
    wasm() {
      if (!bytes) {
        const s = atob(B64);
        bytes = new Uint8Array(s.length);
        for (let i = 0; i < s.length; i++) bytes[i] = s.charCodeAt(i);
      }
      return bytes;
    },
    workerUrl() {
      if (!workerUrl) workerUrl = URL.createObjectURL(new Blob([WORKER], { type: 'text/javascript' }));
      return workerUrl;
    },
  };
})();
`;

let html = readFileSync(join(wwwDir, 'index.html'), 'utf8');
const links = /[ \t]*<link rel="stylesheet" href="[^"]+">\n/g;
if ((html.match(links) || []).length !== STYLES.length) throw new Error(`index.html: expected ${STYLES.length} stylesheet links`);
html = html.replace(links, '');
// No manifest from file:// (it would be a second file read; nothing installs from there).
html = html.replace(/[ \t]*<link rel="manifest" href="[^"]+">\n/, '');
html = html.replace('</head>', `<style>\n${css}\n</style>\n</head>`);
const tag = '<script type="module" src="main.js"></script>';
if (!html.includes(tag)) throw new Error('index.html: main.js script tag not found');
html = html.replace(tag, () => `<script>${boot}</script>\n<script type="module">\n${scriptSafe(appSrc)}\n</script>`);
writeFileSync(outFile, html);
