//! What the end-to-end test and the browser benchmark share: a static file server for `dist/`
//! on 127.0.0.1, chromedriver as a child process, a WebDriver session with Chromium's arguments
//! from `webdriver.json`, and small bounded page helpers (every wait ends within [`MAX_WAIT`]).
//!
//! Cleanup does not depend on the test passing: [`Browser`] owns the server, the driver and the
//! browser profile, and its `Drop` kills chromedriver's whole process group (Chromium included)
//! and removes the profile, on success, failure or panic alike.

// Each of the two crates that include this file uses a different part of it.
#![allow(dead_code)]

use std::fs;
use std::future::Future;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::path::{Component, Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use fantoccini::wd::{Capabilities, TimeoutConfiguration};
use fantoccini::{Client, ClientBuilder};
use serde_json::{json, Value};

/// The longest any single wait may take.
pub const MAX_WAIT: Duration = Duration::from_secs(30);

/// The environment variable naming the built bundle (`dist/`). Unset: the test skips.
pub const DIST_ENV: &str = "HUMP_E2E_DIST";

/// Result of one step: the error says what was expected and what was seen.
pub type Step<T = ()> = Result<T, String>;

/// The bundle directory from `HUMP_E2E_DIST` (relative paths are taken from the crate root), or
/// `None` when the variable is unset. Set but without an `index.html`: an error, not a skip.
pub fn dist_dir() -> Step<Option<PathBuf>> {
    let Some(raw) = std::env::var_os(DIST_ENV) else {
        return Ok(None);
    };
    let mut dir = PathBuf::from(raw);
    if dir.is_relative() {
        dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    }
    if !dir.join("index.html").is_file() {
        return Err(format!(
            "{DIST_ENV}={} has no index.html: build the bundle first (trunk build --release --offline)",
            dir.display()
        ));
    }
    Ok(Some(dir))
}

/// A directory under the system temp dir, unique to this process, removed on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    pub fn new(prefix: &str) -> io::Result<Self> {
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let path = std::env::temp_dir().join(format!("{prefix}-{}-{nanos:09}", std::process::id()));
        fs::create_dir_all(&path)?;
        Ok(Self(path))
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

// --- static file server ----------------------------------------------------------------------

/// Serves one directory over HTTP/1.1 on 127.0.0.1 (an ephemeral port), one thread per
/// connection, `Connection: close`. GET and HEAD only; `/` is `index.html`; query strings and
/// fragments are ignored; paths cannot leave the directory. Stops on drop.
pub struct StaticServer {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl StaticServer {
    pub fn start(root: &Path) -> io::Result<Self> {
        let listener = TcpListener::bind("127.0.0.1:0")?;
        let addr = listener.local_addr()?;
        let stop = Arc::new(AtomicBool::new(false));
        let root = root.to_path_buf();
        let thread = {
            let stop = Arc::clone(&stop);
            thread::Builder::new()
                .name("e2e-static-server".into())
                .spawn(move || {
                    for stream in listener.incoming() {
                        if stop.load(Ordering::SeqCst) {
                            break;
                        }
                        let Ok(stream) = stream else { continue };
                        let root = root.clone();
                        let _ = thread::Builder::new().name("e2e-static-conn".into()).spawn(
                            move || {
                                let _ = serve_one(stream, &root);
                            },
                        );
                    }
                })?
        };
        Ok(Self {
            addr,
            stop,
            thread: Some(thread),
        })
    }

    /// `http://127.0.0.1:PORT/`
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }
}

impl Drop for StaticServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        // Wake the accept loop so that it sees the flag.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_secs(1));
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "json" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "txt" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn serve_one(stream: TcpStream, root: &Path) -> io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(10)))?;
    stream.set_write_timeout(Some(Duration::from_secs(10)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    // Drain the headers (a GET has no body we care about).
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 || line == "\r\n" || line == "\n" {
            break;
        }
    }
    let mut parts = request_line.split_whitespace();
    let method = parts.next().unwrap_or("");
    let target = parts.next().unwrap_or("/");
    let mut out = stream;
    if method != "GET" && method != "HEAD" {
        return respond(&mut out, "405 Method Not Allowed", "text/plain", b"", true);
    }
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let mut file = root.to_path_buf();
    for piece in Path::new(path.trim_start_matches('/')).components() {
        match piece {
            Component::Normal(name) => file.push(name),
            Component::CurDir => {}
            _ => return respond(&mut out, "404 Not Found", "text/plain", b"not found", true),
        }
    }
    if file.is_dir() {
        file.push("index.html");
    }
    match fs::read(&file) {
        Ok(body) => respond(
            &mut out,
            "200 OK",
            content_type(&file),
            &body,
            method == "GET",
        ),
        Err(_) => respond(&mut out, "404 Not Found", "text/plain", b"not found", true),
    }
}

fn respond(
    out: &mut TcpStream,
    status: &str,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> io::Result<()> {
    write!(
        out,
        "HTTP/1.1 {status}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    if with_body {
        out.write_all(body)?;
    }
    out.flush()?;
    let _ = out.shutdown(Shutdown::Write);
    // Let the client read everything before the socket closes.
    let _ = out.read(&mut [0u8; 64]);
    Ok(())
}

// --- chromedriver ----------------------------------------------------------------------------

/// chromedriver on a free 127.0.0.1 port, in its own process group so that dropping it kills
/// the driver and every Chromium process it started. Its output goes to a log file that
/// failures quote.
pub struct Chromedriver {
    child: Child,
    port: u16,
    log: PathBuf,
}

impl Chromedriver {
    pub fn start(log_dir: &Path) -> Step<Self> {
        let program = std::env::var("CHROMEDRIVER").unwrap_or_else(|_| "chromedriver".into());
        let port = free_port().map_err(|e| format!("no free port: {e}"))?;
        let log = log_dir.join("chromedriver.log");
        let out = fs::File::create(&log).map_err(|e| format!("{}: {e}", log.display()))?;
        let err = out.try_clone().map_err(|e| e.to_string())?;
        let child = Command::new(&program)
            .arg(format!("--port={port}"))
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .process_group(0)
            .spawn()
            .map_err(|e| format!("cannot start {program}: {e} (set CHROMEDRIVER)"))?;
        let mut driver = Self { child, port, log };
        let deadline = Instant::now() + MAX_WAIT;
        loop {
            let addr = SocketAddr::from(([127, 0, 0, 1], port));
            if TcpStream::connect_timeout(&addr, Duration::from_millis(200)).is_ok() {
                return Ok(driver);
            }
            if let Ok(Some(status)) = driver.child.try_wait() {
                return Err(format!(
                    "chromedriver exited at start ({status}); log:\n{}",
                    driver.log_tail()
                ));
            }
            if Instant::now() > deadline {
                return Err(format!(
                    "chromedriver did not listen on port {port} within {MAX_WAIT:?}; log:\n{}",
                    driver.log_tail()
                ));
            }
            thread::sleep(Duration::from_millis(100));
        }
    }

    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}", self.port)
    }

    /// The last lines of chromedriver's output.
    pub fn log_tail(&self) -> String {
        let text = fs::read_to_string(&self.log).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        lines[lines.len().saturating_sub(20)..].join("\n")
    }
}

impl Drop for Chromedriver {
    fn drop(&mut self) {
        // The group id is the child's pid (process_group(0)); `kill -KILL -- -PGID` takes
        // Chromium down with the driver.
        let group = format!("-{}", self.child.id());
        let _ = Command::new("kill")
            .args(["-KILL", "--", &group])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn free_port() -> io::Result<u16> {
    Ok(TcpListener::bind("127.0.0.1:0")?.local_addr()?.port())
}

/// Chromium's capabilities: the arguments of `webdriver.json` (the file the browser tests use)
/// plus a fresh profile directory and a fixed window size; `/usr/bin/chromium` (or $CHROMIUM)
/// as the binary when it exists.
pub fn capabilities(user_data_dir: &Path) -> Step<Capabilities> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("webdriver.json");
    let text = fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut caps: Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let options = caps
        .get_mut("goog:chromeOptions")
        .and_then(Value::as_object_mut)
        .ok_or_else(|| format!("{} has no goog:chromeOptions object", file.display()))?;
    let args = options
        .entry("args")
        .or_insert_with(|| json!([]))
        .as_array_mut()
        .ok_or_else(|| format!("{}: goog:chromeOptions.args is not a list", file.display()))?;
    args.push(json!(format!(
        "--user-data-dir={}",
        user_data_dir.display()
    )));
    args.push(json!("--window-size=1280,1000"));
    let binary = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if Path::new(&binary).is_file() {
        options.insert("binary".into(), json!(binary));
    }
    match caps {
        Value::Object(map) => Ok(map),
        _ => Err(format!("{} is not a JSON object", file.display())),
    }
}

// --- the browser -----------------------------------------------------------------------------

/// Everything one run needs: the page server, chromedriver, the profile and the session.
/// Field order is drop order: the session handle, then the driver (and Chromium), then the
/// profile directory and the server.
pub struct Browser {
    pub client: Client,
    pub page_url: String,
    pub artifacts: PathBuf,
    driver: Chromedriver,
    _profile: TempDir,
    _server: StaticServer,
}

impl Browser {
    /// Serves `dist`, starts chromedriver and opens a session (each bounded by [`MAX_WAIT`]).
    pub async fn start(dist: &Path) -> Step<Self> {
        let server = StaticServer::start(dist).map_err(|e| format!("static server: {e}"))?;
        let profile = TempDir::new("hump-e2e").map_err(|e| format!("temp dir: {e}"))?;
        let artifacts = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("e2e");
        fs::create_dir_all(&artifacts).map_err(|e| format!("{}: {e}", artifacts.display()))?;
        let driver = Chromedriver::start(&artifacts)?;
        let profile_dir = profile.path().join("chromium");
        let caps = capabilities(&profile_dir)?;
        let mut connector = hyper_util::client::legacy::connect::HttpConnector::new();
        connector.set_connect_timeout(Some(Duration::from_secs(5)));
        let client = bounded("open a WebDriver session", async {
            ClientBuilder::new(connector)
                .capabilities(caps)
                .connect(&driver.url())
                .await
                .map_err(|e| e.to_string())
        })
        .await
        .map_err(|e| format!("{e}; chromedriver log:\n{}", driver.log_tail()))?;
        let timeouts = TimeoutConfiguration::new(Some(MAX_WAIT), Some(MAX_WAIT), None);
        let set = bounded("set session timeouts", async {
            client.update_timeouts(timeouts).await.map_err(cmd)
        })
        .await;
        let browser = Self {
            client,
            page_url: server.url(),
            artifacts,
            driver,
            _profile: profile,
            _server: server,
        };
        set?;
        Ok(browser)
    }

    /// Ends the session (bounded); `Drop` kills whatever is left either way.
    pub async fn close(self) {
        let client = self.client.clone();
        let _ = tokio::time::timeout(Duration::from_secs(10), client.close()).await;
    }

    pub fn driver_log(&self) -> String {
        self.driver.log_tail()
    }

    /// Opens the page and waits for `<body data-ready="true">`.
    pub async fn open(&self) -> Step {
        let url = self.page_url.clone();
        bounded("load the page", async {
            self.client.goto(&url).await.map_err(cmd)
        })
        .await?;
        self.wait_ready().await
    }

    /// Reloads the page and waits for `<body data-ready="true">` again.
    pub async fn reload(&self) -> Step {
        bounded("reload the page", async {
            self.client.refresh().await.map_err(cmd)
        })
        .await?;
        self.wait_ready().await
    }

    /// Loads the page afresh with `hash` (`#d=…`) in its address (through about:blank, so that
    /// a hash-only change still loads the document) and waits until it is ready.
    pub async fn open_with_hash(&self, hash: &str) -> Step {
        let url = format!("{}{hash}", self.page_url);
        bounded("load the page with a hash", async {
            self.client.goto("about:blank").await.map_err(cmd)?;
            self.client.goto(&url).await.map_err(cmd)
        })
        .await?;
        self.wait_ready().await
    }

    pub async fn wait_ready(&self) -> Step {
        self.wait_until(
            "body[data-ready=true] (the wasm module started)",
            "return document.body && document.body.dataset.ready === 'true';",
            vec![],
            MAX_WAIT,
        )
        .await
        .map(|_| ())
    }

    /// Runs `script` (a function body; `arguments` are `args`) and returns its value.
    pub async fn js(&self, what: &str, script: &str, args: Vec<Value>) -> Step<Value> {
        bounded(what, async {
            self.client.execute(script, args).await.map_err(cmd)
        })
        .await
    }

    /// Runs an async `script`: its last argument is the callback that ends it.
    pub async fn js_async(&self, what: &str, script: &str, args: Vec<Value>) -> Step<Value> {
        bounded(what, async {
            self.client.execute_async(script, args).await.map_err(cmd)
        })
        .await
    }

    /// Polls `script` every 50 ms until it returns something truthy (returned), or fails after
    /// `timeout` (at most [`MAX_WAIT`]) quoting the last value it returned.
    pub async fn wait_until(
        &self,
        what: &str,
        script: &str,
        args: Vec<Value>,
        timeout: Duration,
    ) -> Step<Value> {
        let timeout = timeout.min(MAX_WAIT);
        let deadline = Instant::now() + timeout;
        loop {
            let value = self.js(what, script, args.clone()).await?;
            if truthy(&value) {
                return Ok(value);
            }
            if Instant::now() >= deadline {
                return Err(format!(
                    "timed out after {timeout:?} waiting for {what} (last value: {value})"
                ));
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Resolves after two animation frames: whatever the page drew for the last event is on
    /// the canvases.
    pub async fn two_frames(&self) -> Step {
        self.js_async(
            "two animation frames",
            "const done = arguments[arguments.length - 1];\
             requestAnimationFrame(() => requestAnimationFrame(() => done(true)));",
            vec![],
        )
        .await
        .map(|_| ())
    }

    /// Saves a PNG screenshot under the artifacts directory and returns its path.
    pub async fn screenshot(&self, name: &str) -> Step<PathBuf> {
        let png = bounded("screenshot", async {
            self.client.screenshot().await.map_err(cmd)
        })
        .await?;
        let path = self.artifacts.join(format!("{name}.png"));
        fs::write(&path, png).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(path)
    }
}

/// A Chrome DevTools Protocol command through chromedriver's `goog/cdp/execute` endpoint (to
/// the page's target): what WebDriver cannot do, such as a script that runs before the page's
/// own on every load (`Page.addScriptToEvaluateOnNewDocument`).
#[derive(Debug)]
struct CdpExecute {
    cmd: String,
    params: Value,
}

impl fantoccini::wd::WebDriverCompatibleCommand for CdpExecute {
    fn endpoint(
        &self,
        base_url: &url::Url,
        session_id: Option<&str>,
    ) -> Result<url::Url, url::ParseError> {
        base_url.join(&format!(
            "session/{}/goog/cdp/execute",
            session_id.unwrap_or_default()
        ))
    }

    fn method_and_body(&self, _request_url: &url::Url) -> (http::Method, Option<String>) {
        let body = json!({ "cmd": self.cmd, "params": self.params });
        (http::Method::POST, Some(body.to_string()))
    }
}

impl Browser {
    /// Runs the DevTools command `cmd` with `params`; returns its result.
    pub async fn cdp(&self, cmd: &str, params: Value) -> Step<Value> {
        let command = CdpExecute {
            cmd: cmd.to_string(),
            params,
        };
        bounded(cmd, async {
            self.client.issue_cmd(command).await.map_err(self::cmd)
        })
        .await
    }

    /// Makes `source` run before the page's own scripts on every later load (and reload) of
    /// this session; returns the identifier that [`Browser::forget_on_load`] takes.
    pub async fn run_on_load(&self, source: &str) -> Step<String> {
        let v = self
            .cdp(
                "Page.addScriptToEvaluateOnNewDocument",
                json!({ "source": source }),
            )
            .await?;
        v.get("identifier")
            .and_then(Value::as_str)
            .map(str::to_string)
            .ok_or_else(|| format!("Page.addScriptToEvaluateOnNewDocument returned {v}"))
    }

    /// Stops a script of [`Browser::run_on_load`] from running at later loads.
    pub async fn forget_on_load(&self, identifier: &str) -> Step {
        self.cdp(
            "Page.removeScriptToEvaluateOnNewDocument",
            json!({ "identifier": identifier }),
        )
        .await
        .map(|_| ())
    }
}

/// `fut`, failing with a message naming `what` if it takes longer than [`MAX_WAIT`].
pub async fn bounded<T>(what: &str, fut: impl Future<Output = Step<T>>) -> Step<T> {
    match tokio::time::timeout(MAX_WAIT, fut).await {
        Ok(result) => result.map_err(|e| format!("{what}: {e}")),
        Err(_) => Err(format!("{what}: no answer within {MAX_WAIT:?}")),
    }
}

fn cmd(error: fantoccini::error::CmdError) -> String {
    error.to_string()
}

/// JavaScript truthiness of a JSON value.
pub fn truthy(value: &Value) -> bool {
    match value {
        Value::Null => false,
        Value::Bool(b) => *b,
        Value::Number(n) => n.as_f64().is_some_and(|x| x != 0.0 && !x.is_nan()),
        Value::String(s) => !s.is_empty(),
        Value::Array(_) | Value::Object(_) => true,
    }
}

/// A current-thread tokio runtime with timers (the WebDriver client is async).
pub fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a current-thread tokio runtime")
}
