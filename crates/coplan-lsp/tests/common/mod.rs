//! A small LSP client for end-to-end tests: starts a server process, frames
//! JSON-RPC messages over its stdio, answers the server's own requests
//! (`window/workDoneProgress/create`, …) with `null`, and waits for
//! responses and notifications with timeouts, so that a hang fails a test
//! instead of blocking it.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// How long any single wait may take.
pub const TIMEOUT: Duration = Duration::from_secs(30);

type Inbox = Arc<(Mutex<Vec<Value>>, Condvar)>;

/// A running server and its messages.
pub struct Client {
    child: Child,
    stdin: Arc<Mutex<ChildStdin>>,
    inbox: Inbox,
    next_id: i64,
}

fn frame(body: &[u8]) -> Vec<u8> {
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend_from_slice(body);
    out
}

fn read_message(reader: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length:") {
            length = v.trim().parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    reader.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

impl Client {
    /// Starts `program` with `args`.
    pub fn start(program: &str, args: &[&str]) -> Client {
        Client::start_answering(program, args, true)
    }

    /// Starts `program`; `answer` says whether the server's own requests
    /// are answered (a client that never answers them tests timeouts).
    pub fn start_answering(program: &str, args: &[&str], answer: bool) -> Client {
        let mut child = Command::new(program)
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("the server starts");
        let stdin = Arc::new(Mutex::new(child.stdin.take().unwrap()));
        let stdout = child.stdout.take().unwrap();
        let inbox: Inbox = Arc::default();
        let (inbox2, stdin2) = (inbox.clone(), stdin.clone());
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            while let Some(msg) = read_message(&mut reader) {
                // A request from the server: answer it.
                if answer && msg.get("method").is_some() && msg.get("id").is_some() {
                    let reply = json!({"jsonrpc": "2.0", "id": msg["id"], "result": null});
                    let bytes = frame(reply.to_string().as_bytes());
                    let _ = stdin2.lock().unwrap().write_all(&bytes);
                }
                let (lock, cvar) = &*inbox2;
                lock.lock().unwrap().push(msg);
                cvar.notify_all();
            }
        });
        Client {
            child,
            stdin,
            inbox,
            next_id: 1,
        }
    }

    /// Starts the `coplan-lsp` binary of this package.
    pub fn server() -> Client {
        Client::start(server_exe(), &[])
    }

    /// The server, talking to a client that never answers its requests.
    pub fn server_never_answering() -> Client {
        Client::start_answering(server_exe(), &[], false)
    }

    /// Writes raw bytes.
    pub fn send_raw(&self, bytes: &[u8]) {
        let mut stdin = self.stdin.lock().unwrap();
        stdin.write_all(bytes).unwrap();
        stdin.flush().unwrap();
    }

    /// Sends a framed message.
    pub fn send(&self, msg: &Value) {
        self.send_raw(&frame(msg.to_string().as_bytes()));
    }

    /// Sends a notification.
    pub fn notify(&self, method: &str, params: Value) {
        let mut msg = json!({"jsonrpc": "2.0", "method": method});
        if !params.is_null() {
            msg["params"] = params;
        }
        self.send(&msg);
    }

    /// Sends a request and waits for its response (the whole message).
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let mut msg = json!({"jsonrpc": "2.0", "id": id, "method": method});
        if !params.is_null() {
            msg["params"] = params;
        }
        self.send(&msg);
        self.wait_for(&format!("response to {method}"), |m| {
            m.get("id") == Some(&json!(id)) && m.get("method").is_none()
        })
    }

    /// The `result` of a request (panics on an error response).
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        let r = self.request(method, params);
        assert!(r.get("error").is_none(), "{method} failed: {r}");
        r["result"].clone()
    }

    /// Waits until a message satisfying `pred` has arrived; returns the first.
    pub fn wait_for(&self, what: &str, pred: impl Fn(&Value) -> bool) -> Value {
        self.wait_for_within(what, TIMEOUT, pred)
            .unwrap_or_else(|| panic!("timed out waiting for {what}"))
    }

    /// Like [`wait_for`](Self::wait_for) with a timeout; `None` when it passed.
    pub fn wait_for_within(
        &self,
        _what: &str,
        timeout: Duration,
        pred: impl Fn(&Value) -> bool,
    ) -> Option<Value> {
        let deadline = Instant::now() + timeout;
        let (lock, cvar) = &*self.inbox;
        let mut msgs = lock.lock().unwrap();
        loop {
            if let Some(m) = msgs.iter().find(|m| pred(m)) {
                return Some(m.clone());
            }
            let now = Instant::now();
            if now >= deadline {
                return None;
            }
            msgs = cvar.wait_timeout(msgs, deadline - now).unwrap().0;
        }
    }

    /// Every message received so far.
    pub fn messages(&self) -> Vec<Value> {
        self.inbox.0.lock().unwrap().clone()
    }

    /// `initialize` + `initialized` with the given client capabilities and options.
    pub fn initialize(&mut self, capabilities: Value, options: Value) -> Value {
        let result = self.call(
            "initialize",
            json!({"processId": null, "rootUri": null, "capabilities": capabilities, "initializationOptions": options}),
        );
        self.notify("initialized", json!({}));
        result
    }

    /// `didOpen`.
    pub fn open(&self, uri: &str, version: i64, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "coplan", "version": version, "text": text}}),
        );
    }

    /// `didChange` with the full text.
    pub fn change(&self, uri: &str, version: i64, text: &str) {
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]}),
        );
    }

    /// Waits for `publishDiagnostics` of `uri` at `version`; returns its diagnostics.
    pub fn diagnostics(&self, uri: &str, version: i64) -> Vec<Value> {
        let m = self.wait_for(&format!("diagnostics of {uri} v{version}"), |m| {
            m["method"] == "textDocument/publishDiagnostics"
                && m["params"]["uri"] == uri
                && m["params"]["version"] == version
        });
        m["params"]["diagnostics"]
            .as_array()
            .cloned()
            .unwrap_or_default()
    }

    /// `shutdown` + `exit`, then waits for the process.
    pub fn shutdown(mut self) -> std::process::ExitStatus {
        let _ = self.call("shutdown", Value::Null);
        self.exit()
    }

    /// `exit` (with or without a `shutdown` before it), then waits for the process.
    pub fn exit(mut self) -> std::process::ExitStatus {
        self.notify("exit", Value::Null);
        let deadline = Instant::now() + TIMEOUT;
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status;
            }
            assert!(Instant::now() < deadline, "the server did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn server_exe() -> &'static str {
    match option_env!("CARGO_BIN_EXE_coplan-lsp") {
        Some(exe) => exe,
        None => panic!("only a test of coplan-lsp knows its server binary"),
    }
}

/// The text of a shipped task.
pub fn task(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../tasks/{name}.coplan",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The `file://` URI of a shipped task.
pub fn task_uri(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tasks")
        .join(format!("{name}.coplan"));
    let path = path.canonicalize().unwrap_or(path);
    format!("file://{}", path.display())
}

/// The zero-based line and UTF-16 column of the `nth` `needle` after `TASK:`.
pub fn pos(text: &str, needle: &str, nth: usize) -> Value {
    let body = text.find("TASK:").unwrap_or(0);
    let offset = body + text[body..].match_indices(needle).nth(nth).unwrap().0;
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .encode_utf16()
        .count();
    json!({"line": line, "character": col})
}

impl Client {
    /// `textDocument/codeLens`, each lens resolved with `codeLens/resolve`.
    pub fn resolved_lenses(&mut self, uri: &str) -> Value {
        let lenses = self.call(
            "textDocument/codeLens",
            json!({"textDocument": {"uri": uri}}),
        );
        let resolved: Vec<Value> = lenses
            .as_array()
            .cloned()
            .unwrap_or_default()
            .into_iter()
            .map(|l| self.call("codeLens/resolve", l))
            .collect();
        Value::Array(resolved)
    }
}
