// Starts the designer: imports the wasm-bindgen glue Trunk built and instantiates the module.
// A file rather than Trunk's inline loader, so that the page runs under a Content-Security-
// Policy without 'unsafe-inline' (index.html). Trunk writes the hashed names of the glue and
// the module into <meta name="hump-js"> and <meta name="hump-wasm"> (Trunk.toml,
// pattern_script); both are preloaded with their integrity by Trunk.
const meta = (name) => document.querySelector(`meta[name="${name}"]`)?.content;
const js = meta('hump-js');
const wasm = meta('hump-wasm');
if (!js || !wasm) {
  throw new Error('the page has no hump-js/hump-wasm meta tags (not built by trunk?)');
}
const glue = await import(js);
await glue.default({ module_or_path: wasm });
