//! Splitting the client's byte stream into `Content-Length` frames, and
//! finding the next frame again after a broken one.
//!
//! A frame whose header is broken (no length, a length that is not a
//! number, overflows or exceeds [`MAX_BODY`]) or whose body is cut short by
//! the next frame's header is reported as [`Frame::Broken`], and reading
//! resumes at the next `Content-Length:` header. A length longer than the
//! body that follows it is noticed when the next header arrives, or when the
//! client falls silent after a complete JSON body; the body is then taken as
//! it is. So no announced length can make the server wait for bytes that
//! never come while the client waits for an answer.

use std::time::Duration;

use tokio::io::{AsyncRead, AsyncReadExt};

/// The largest body accepted.
pub const MAX_BODY: usize = 256 * 1024 * 1024;

/// The largest header block (all header lines of one frame).
const MAX_HEADER: usize = 64 * 1024;

/// How long the reader waits for more of a body that is complete JSON
/// already before it takes that JSON as the body.
const QUIET: Duration = Duration::from_millis(300);

const HEADER_NAME: &[u8] = b"content-length:";

/// One frame of the stream.
#[derive(Debug, PartialEq, Eq)]
pub enum Frame {
    /// A body, as the client framed it.
    Body(Vec<u8>),
    /// A frame that could not be read; the reader skipped to the next header.
    Broken(&'static str),
}

/// Reads frames from `input`.
#[derive(Debug)]
pub struct Frames<R> {
    input: R,
    buf: Vec<u8>,
    eof: bool,
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The start of the next `Content-Length:` header (any case) in `bytes`.
fn next_header(bytes: &[u8]) -> Option<usize> {
    bytes
        .windows(HEADER_NAME.len())
        .position(|w| w.eq_ignore_ascii_case(HEADER_NAME))
}

/// The end of the header block (after its blank line) and where the blank
/// line starts, for `\r\n\r\n` or a bare `\n\n`.
fn header_end(bytes: &[u8]) -> Option<(usize, usize)> {
    let crlf = find(bytes, b"\r\n\r\n").map(|i| (i + 4, i));
    let lf = find(bytes, b"\n\n").map(|i| (i + 2, i));
    match (crlf, lf) {
        (Some(a), Some(b)) => Some(if a.1 <= b.1 { a } else { b }),
        (a, b) => a.or(b),
    }
}

/// The body length announced by a header block.
fn content_length(headers: &[u8]) -> Result<usize, &'static str> {
    let text = std::str::from_utf8(headers).map_err(|_| "header is not UTF-8")?;
    let mut length = None;
    for line in text.lines() {
        let Some((name, value)) = line.split_once(':') else {
            continue;
        };
        if name.trim().eq_ignore_ascii_case("content-length") {
            let value = value.trim();
            if value.is_empty() || !value.bytes().all(|b| b.is_ascii_digit()) {
                return Err("Content-Length is not a number");
            }
            let n: usize = value.parse().map_err(|_| "Content-Length overflows")?;
            if n > MAX_BODY {
                return Err("Content-Length exceeds the largest message accepted");
            }
            length = Some(n);
        }
    }
    length.ok_or("no Content-Length header")
}

/// The length of the complete JSON value at the start of `bytes`, when there
/// is one and only white space follows it.
fn complete_json(bytes: &[u8]) -> Option<usize> {
    let mut values = serde_json::Deserializer::from_slice(bytes).into_iter::<serde_json::Value>();
    values.next()?.ok()?;
    let end = values.byte_offset();
    bytes[end..]
        .iter()
        .all(u8::is_ascii_whitespace)
        .then_some(end)
}

impl<R: AsyncRead + Unpin> Frames<R> {
    /// Frames of `input`.
    pub fn new(input: R) -> Frames<R> {
        Frames {
            input,
            buf: Vec::new(),
            eof: false,
        }
    }

    /// Reads more bytes; false at the end of the input.
    async fn fill(&mut self) -> bool {
        if self.eof {
            return false;
        }
        let mut chunk = [0u8; 64 * 1024];
        match self.input.read(&mut chunk).await {
            Ok(0) | Err(_) => {
                self.eof = true;
                false
            }
            Ok(n) => {
                self.buf.extend_from_slice(&chunk[..n]);
                true
            }
        }
    }

    /// Like [`fill`](Self::fill), but gives up after `wait`; `None` when the
    /// time passed without input.
    async fn fill_within(&mut self, wait: Duration) -> Option<bool> {
        tokio::time::timeout(wait, self.fill()).await.ok()
    }

    /// Drops everything before the next `Content-Length:` header after
    /// `from`, reading as far as needed.
    async fn skip_to_next_header(&mut self, from: usize) {
        let mut scanned = from.min(self.buf.len());
        loop {
            if let Some(i) = next_header(&self.buf[scanned..]) {
                self.buf.drain(..scanned + i);
                return;
            }
            // Keep a possible start of the header name across reads.
            scanned = self
                .buf
                .len()
                .saturating_sub(HEADER_NAME.len() - 1)
                .max(scanned);
            if !self.fill().await {
                self.buf.clear();
                return;
            }
        }
    }

    /// The next frame; `None` at the end of the input.
    pub async fn next(&mut self) -> Option<Frame> {
        loop {
            let start = self.buf.iter().position(|b| !b.is_ascii_whitespace());
            match start {
                Some(s) => {
                    self.buf.drain(..s);
                    break;
                }
                None => {
                    self.buf.clear();
                    if !self.fill().await {
                        return None;
                    }
                }
            }
        }
        let (body_start, blank) = loop {
            if let Some(end) = header_end(&self.buf) {
                break end;
            }
            if self.buf.len() > MAX_HEADER {
                self.skip_to_next_header(1).await;
                return Some(Frame::Broken("header too long"));
            }
            if !self.fill().await {
                return (!self.buf.is_empty()).then_some(Frame::Broken("input ended in a header"));
            }
        };
        let length = match content_length(&self.buf[..blank]) {
            Ok(n) => n,
            Err(why) => {
                // The next header may be inside this header block (after the
                // rest of a body that was longer than announced).
                self.skip_to_next_header(1).await;
                return Some(Frame::Broken(why));
            }
        };
        self.body(body_start, length).await
    }

    /// The body of `length` bytes at `start`, or what the stream shows the
    /// body really is.
    async fn body(&mut self, start: usize, length: usize) -> Option<Frame> {
        let mut scanned = start;
        loop {
            if self.buf.len() >= start + length {
                return Some(self.take_body(start, length));
            }
            // The next frame's header inside the announced body: the length
            // was too long (or this body is broken).
            if let Some(i) = next_header(&self.buf[scanned..]) {
                let at = scanned + i;
                let body = &self.buf[start..at];
                if complete_json(body).is_some() {
                    let body = body.to_vec();
                    self.buf.drain(..at);
                    return Some(Frame::Body(body));
                }
                // A `Content-Length:` inside a JSON string: keep reading.
                scanned = at + 1;
            } else {
                scanned = self
                    .buf
                    .len()
                    .saturating_sub(HEADER_NAME.len() - 1)
                    .max(scanned);
            }
            match self.fill_within(QUIET).await {
                Some(true) => {}
                Some(false) => {
                    // The input ended inside the body.
                    let body = self.buf.split_off(start.min(self.buf.len()));
                    self.buf.clear();
                    return Some(match complete_json(&body) {
                        Some(_) => Frame::Body(body),
                        None => Frame::Broken("input ended inside a body"),
                    });
                }
                None => {
                    // Quiet: a body that is complete JSON is all there is.
                    if complete_json(&self.buf[start..]).is_some() {
                        let body = self.buf.split_off(start);
                        self.buf.clear();
                        return Some(Frame::Body(body));
                    }
                    if !self.fill().await {
                        return Some(Frame::Broken("input ended inside a body"));
                    }
                }
            }
        }
    }

    /// The `length` bytes at `start`, unless they run into the next frame's
    /// header (a length too long by less than the next frame): then the
    /// JSON before that header, and reading resumes at the header.
    fn take_body(&mut self, start: usize, length: usize) -> Frame {
        let body = &self.buf[start..start + length];
        if let Some(i) = next_header(body) {
            if serde_json::from_slice::<serde_json::Value>(body).is_err() {
                let at = start + i;
                let prefix = &self.buf[start..at];
                let frame = match complete_json(prefix) {
                    Some(_) => Frame::Body(prefix.to_vec()),
                    None => Frame::Broken("body runs into the next message"),
                };
                self.buf.drain(..at);
                return frame;
            }
        }
        let body = body.to_vec();
        self.buf.drain(..start + length);
        Frame::Body(body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn framed(body: &str) -> Vec<u8> {
        format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
    }

    async fn all(bytes: Vec<u8>) -> Vec<Frame> {
        let mut frames = Frames::new(&bytes[..]);
        let mut out = Vec::new();
        while let Some(f) = frames.next().await {
            out.push(f);
        }
        out
    }

    fn body(s: &str) -> Frame {
        Frame::Body(s.as_bytes().to_vec())
    }

    #[tokio::test]
    async fn well_formed_frames_pass_unchanged() {
        let mut bytes = framed(r#"{"a":1}"#);
        bytes.extend(framed(r#"{"b":"Content-Length: 3"}"#));
        assert_eq!(
            all(bytes).await,
            vec![body(r#"{"a":1}"#), body(r#"{"b":"Content-Length: 3"}"#)]
        );
    }

    #[tokio::test]
    async fn a_broken_header_is_skipped_up_to_the_next_frame() {
        for header in [
            "Content-Length: abc\r\n\r\n",
            "Content-Length: 99999999999999999999999\r\n\r\n",
            "Content-Length: 999999999999\r\n\r\n",
            "Content-Type: x\r\n\r\n",
        ] {
            let mut bytes = header.as_bytes().to_vec();
            bytes.extend_from_slice(br#"{"lost":1}"#);
            bytes.extend(framed(r#"{"a":1}"#));
            let frames = all(bytes).await;
            assert!(
                matches!(frames[0], Frame::Broken(_)),
                "{header}: {frames:?}"
            );
            assert_eq!(frames[1..], [body(r#"{"a":1}"#)], "{header}");
        }
    }

    #[tokio::test]
    async fn a_length_too_short_or_too_long_does_not_lose_the_next_frame() {
        let short = r#"{"a":11111}"#;
        let mut bytes = format!("Content-Length: 5\r\n\r\n{short}").into_bytes();
        bytes.extend(framed(r#"{"b":1}"#));
        let frames = all(bytes).await;
        // The first five bytes (no JSON: the guard answers a parse error),
        // the rest of that body (no header), then the next frame.
        assert_eq!(frames[0], body(r#"{"a":"#), "{frames:?}");
        assert!(matches!(frames[1], Frame::Broken(_)), "{frames:?}");
        assert_eq!(frames[2..], [body(r#"{"b":1}"#)]);

        let mut bytes = format!("Content-Length: 200\r\n\r\n{short}").into_bytes();
        bytes.extend(framed(r#"{"b":1}"#));
        assert_eq!(all(bytes).await, vec![body(short), body(r#"{"b":1}"#)]);
    }

    #[tokio::test]
    async fn a_too_long_length_with_a_silent_client_takes_the_json_it_has() {
        let (mut client, server) = tokio::io::duplex(1024);
        let mut frames = Frames::new(server);
        use tokio::io::AsyncWriteExt;
        client
            .write_all(b"Content-Length: 100000000\r\n\r\n{\"a\":1}")
            .await
            .unwrap();
        let got = tokio::time::timeout(Duration::from_secs(10), frames.next())
            .await
            .expect("no wait for bytes that never come");
        assert_eq!(got, Some(body(r#"{"a":1}"#)));
    }
}
