// The page's first script (a file, so that the Content-Security-Policy in index.html can allow
// no inline script). If the module cannot start, say why instead of "Loading…" for ever. It is
// built with WebAssembly SIMD (.cargo/config.toml): Chrome/Edge 91+, Firefox 89+, Safari 16.4+.
// It also keeps what the policy refused, for this tab's whole session (sessionStorage
// "hump-csp-violations", read by the e2e test after all its reloads), and says so on the page.
(function () {
  document.addEventListener('securitypolicyviolation', function (e) {
    var what = e.violatedDirective + ' refused ' + (e.blockedURI || 'an inline script or style')
      + (e.sourceFile ? ' at ' + e.sourceFile + ':' + e.lineNumber : '')
      + (e.sample ? ' (' + e.sample + ')' : '');
    try {
      var seen = JSON.parse(sessionStorage.getItem('hump-csp-violations') || '[]');
      seen.push(what);
      sessionStorage.setItem('hump-csp-violations', JSON.stringify(seen.slice(-50)));
    } catch (err) { /* storage unavailable: the console has it */ }
    console.error('Content-Security-Policy: ' + what);
  });
  function fail(why) {
    if (document.body && document.body.dataset.ready === 'true') return;
    var s = document.getElementById('status');
    if (s) { s.textContent = why; s.className = 'status alarm'; }
  }
  var simd = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0,
    10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);
  if (typeof WebAssembly !== 'object') {
    addEventListener('DOMContentLoaded', function () { fail('This browser has no WebAssembly: the designer cannot run here.'); });
  } else if (!WebAssembly.validate(simd)) {
    addEventListener('DOMContentLoaded', function () { fail('This browser lacks WebAssembly SIMD, which the designer needs (Chrome or Edge 91+, Firefox 89+, Safari 16.4+).'); });
  }
  addEventListener('error', function (e) { fail('The designer could not start: ' + (e.message || 'a script failed to load') + '.'); });
  addEventListener('unhandledrejection', function (e) { fail('The designer could not start: ' + (e.reason && e.reason.message || e.reason) + '.'); });
})();
