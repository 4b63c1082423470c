//! A guard in front of tower-lsp's reader.
//!
//! tower-lsp 0.20 stops reading its input after the first message that is not
//! JSON or not a JSON-RPC message (its framed stream ends after a decode
//! error), so one malformed message would leave the server deaf. This guard
//! reads the framed messages itself and forwards the well-formed ones; in
//! place of a malformed one it forwards a request with id `null` to the
//! internal method [`PARSE_ERROR`] or [`INVALID_REQUEST`], whose handlers
//! answer with the JSON-RPC error that the message deserves (id `null`, as
//! JSON-RPC prescribes when the id cannot be known). The server keeps serving.
//! Frames are read by [`crate::frames`], which finds the next frame again
//! after a broken header or a wrong length.
//! After `exit` the guard ends the server's input, so the server stops even
//! when the client keeps its end of the pipe open.
//!
//! It also smooths over what real clients send and tower-lsp refuses:
//! `"params": null` (Eglot and LSP4IJ send it with `shutdown`; tower-lsp 0.20
//! answers -32602) is dropped, and a body that is not valid UTF-8 is decoded
//! with replacement characters and forwarded, followed by the internal
//! notification [`INVALID_UTF8`] so that the server can say so. It records
//! whether `shutdown` came before the input ended ([`Session`]), which
//! decides the exit code.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde_json::Value;
use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt};

use crate::frames::{Frame, Frames};

/// The internal method that answers "parse error" (-32700).
pub const PARSE_ERROR: &str = "coplan/internal/parseError";
/// The internal method that answers "invalid request" (-32600).
pub const INVALID_REQUEST: &str = "coplan/internal/invalidRequest";

/// The internal notification sent after a message that was not valid UTF-8
/// (params: `{"method": …}`).
pub const INVALID_UTF8: &str = "coplan/internal/invalidUtf8";

/// What the guard saw of the session.
#[derive(Debug, Default)]
pub struct Session {
    /// A `shutdown` request was received.
    pub shutdown: AtomicBool,
}

fn frame_bytes(body: &[u8]) -> Vec<u8> {
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend_from_slice(body);
    out
}

fn replacement(method: &str) -> Vec<u8> {
    frame_bytes(format!(r#"{{"jsonrpc":"2.0","id":null,"method":"{method}"}}"#).as_bytes())
}

/// True for a JSON-RPC 2.0 request, notification or response.
fn is_message(v: &Value) -> bool {
    let Some(o) = v.as_object() else { return false };
    if o.get("jsonrpc").and_then(Value::as_str) != Some("2.0") {
        return false;
    }
    let id_ok = o
        .get("id")
        .is_none_or(|id| id.is_string() || id.is_i64() || id.is_u64() || id.is_null());
    let method = o.get("method").map(Value::is_string);
    match method {
        Some(true) => id_ok,
        Some(false) => false,
        None => o.contains_key("id") && (o.contains_key("result") || o.contains_key("error")),
    }
}

/// Removes `"params": null`, which JSON-RPC does not allow but clients send.
fn drop_null_params(v: &mut Value) -> bool {
    let Some(o) = v.as_object_mut() else {
        return false;
    };
    if o.get("params").is_some_and(Value::is_null) {
        o.remove("params");
        return true;
    }
    false
}

/// Copies `capabilities.workspace.diagnostics` of `initialize` (the spelling
/// of the protocol) to `diagnostic` (the one lsp-types 0.94 reads).
fn spell_workspace_diagnostics(v: &mut Value) -> bool {
    if v.get("method").and_then(Value::as_str) != Some("initialize") {
        return false;
    }
    let Some(workspace) = v
        .pointer_mut("/params/capabilities/workspace")
        .and_then(Value::as_object_mut)
    else {
        return false;
    };
    match workspace.get("diagnostics").cloned() {
        Some(d) if !workspace.contains_key("diagnostic") => {
            workspace.insert("diagnostic".into(), d);
            true
        }
        _ => false,
    }
}

/// A well-formed message's body, as it is to be forwarded.
fn forward_message(body: &[u8], mut v: Value) -> Vec<u8> {
    if drop_null_params(&mut v) | spell_workspace_diagnostics(&mut v) {
        frame_bytes(v.to_string().as_bytes())
    } else {
        frame_bytes(body)
    }
}

/// The message decoded with replacement characters for invalid UTF-8, when
/// that makes it a JSON-RPC message.
fn lossy_message(body: &[u8]) -> Option<Value> {
    if std::str::from_utf8(body).is_ok() {
        return None;
    }
    let text = String::from_utf8_lossy(body);
    serde_json::from_str::<Value>(&text).ok().filter(is_message)
}

fn invalid_utf8_notice(method: &str) -> Vec<u8> {
    let notice = serde_json::json!({
        "jsonrpc": "2.0",
        "method": INVALID_UTF8,
        "params": {"method": method},
    });
    frame_bytes(notice.to_string().as_bytes())
}

/// Copies framed messages from `input` to `output`, replacing malformed ones.
pub async fn guard<I, O>(input: I, mut output: O, session: Arc<Session>)
where
    I: AsyncRead + Unpin,
    O: AsyncWrite + Unpin,
{
    let mut frames = Frames::new(input);
    while let Some(frame) = frames.next().await {
        let mut exit = false;
        let forward = match frame {
            // The client hears of it as a parse error (id `null`); reading
            // went on at the next frame.
            Frame::Broken(_) => replacement(PARSE_ERROR),
            Frame::Body(body) => match serde_json::from_slice::<Value>(&body) {
                Err(_) => match lossy_message(&body) {
                    Some(mut v) => {
                        let method = v
                            .get("method")
                            .and_then(Value::as_str)
                            .unwrap_or("")
                            .to_string();
                        drop_null_params(&mut v);
                        let mut out = frame_bytes(v.to_string().as_bytes());
                        out.extend(invalid_utf8_notice(&method));
                        out
                    }
                    None => replacement(PARSE_ERROR),
                },
                Ok(v) if !is_message(&v) => replacement(INVALID_REQUEST),
                Ok(v) => {
                    let method = v.get("method").and_then(Value::as_str);
                    exit = method == Some("exit");
                    if method == Some("shutdown") {
                        session.shutdown.store(true, Ordering::SeqCst);
                    }
                    forward_message(&body, v)
                }
            },
        };
        if output.write_all(&forward).await.is_err() || output.flush().await.is_err() {
            return;
        }
        if exit {
            // Nothing after `exit` means anything: end the server's input.
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_recognised() {
        assert!(is_message(
            &serde_json::json!({"jsonrpc": "2.0", "id": 1, "method": "x"})
        ));
        assert!(is_message(
            &serde_json::json!({"jsonrpc": "2.0", "method": "x"})
        ));
        assert!(is_message(
            &serde_json::json!({"jsonrpc": "2.0", "id": 1, "result": null})
        ));
        assert!(!is_message(&serde_json::json!([])));
        assert!(!is_message(
            &serde_json::json!({"jsonrpc": "2.0", "id": [1], "method": "x"})
        ));
        assert!(!is_message(&serde_json::json!({"id": 1, "method": "x"})));
        assert!(!is_message(
            &serde_json::json!({"jsonrpc": "2.0", "method": 3})
        ));
    }

    #[test]
    fn null_params_are_dropped_and_other_params_kept() {
        let mut v =
            serde_json::json!({"jsonrpc": "2.0", "id": 1, "method": "shutdown", "params": null});
        assert!(drop_null_params(&mut v));
        assert!(v.get("params").is_none());
        let mut v = serde_json::json!({"jsonrpc": "2.0", "method": "x", "params": {}});
        assert!(!drop_null_params(&mut v));
        assert!(v.get("params").is_some());
    }

    #[test]
    fn invalid_utf8_is_replaced_only_where_it_is() {
        let mut body =
            br#"{"jsonrpc":"2.0","method":"textDocument/didOpen","params":{"text":"a"#.to_vec();
        body.extend_from_slice(&[0xff, 0xfe]);
        body.extend_from_slice(br#"b"}}"#);
        let v = lossy_message(&body).unwrap();
        assert_eq!(v["params"]["text"], "a\u{fffd}\u{fffd}b");
        assert!(lossy_message(br#"{"jsonrpc":"2.0","method":"x"}"#).is_none());
        assert!(lossy_message(&[0xff]).is_none());
    }
}
