//! A minimal HTTP/1.1 on `std`: one request per connection, read within bounds (the head's
//! size, the number of headers, the body's size, and a deadline), so a malformed or slow client
//! costs a bounded amount of memory and time; and the responses. It knows nothing of routes.

use std::io::{self, Read, Write};
use std::time::{Duration, Instant};

/// The most bytes of a request line and its headers together.
pub const MAX_HEAD: usize = 16 * 1024;
/// The most header lines.
pub const MAX_HEADERS: usize = 64;
/// The longest request target.
pub const MAX_TARGET: usize = 4096;
/// How long one read may wait for the client.
pub const READ_TIMEOUT: Duration = Duration::from_secs(5);
/// How long a client may take to send its whole head.
pub const HEAD_DEADLINE: Duration = Duration::from_secs(10);
/// How long a client may take to send a body.
pub const BODY_DEADLINE: Duration = Duration::from_secs(30);

/// The methods served.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Get,
    Head,
    Post,
}

/// One request, read and checked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    pub method: Method,
    /// The target's path, exactly as sent (never decoded: routes match it whole).
    pub path: String,
    /// The query's `name=value` pairs, values percent-decoded.
    pub query: Vec<(String, String)>,
    /// Header names lowercased, values trimmed.
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Request {
    /// The value of header `name` (lowercase).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// The value of query parameter `name`.
    pub fn param(&self, name: &str) -> Option<&str> {
        self.query
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Why a request was not read: a status to answer with, or a client gone.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HttpError {
    Status(u16, &'static str),
    /// The connection closed or failed before a request arrived: nothing to answer.
    Gone,
}

fn bad(message: &'static str) -> HttpError {
    HttpError::Status(400, message)
}

/// Reads one request from `stream` (whose read timeout the caller set to `READ_TIMEOUT`),
/// accepting a body of at most `max_body` bytes.
pub fn read_request(stream: &mut impl Read, max_body: usize) -> Result<Request, HttpError> {
    let start = Instant::now();
    let mut buffer = Vec::with_capacity(1024);
    let head_end = loop {
        if let Some(at) = find(&buffer, b"\r\n\r\n") {
            break at;
        }
        if buffer.len() > MAX_HEAD {
            return Err(HttpError::Status(431, "the request head is too large"));
        }
        if start.elapsed() > HEAD_DEADLINE {
            return Err(HttpError::Status(408, "the request took too long"));
        }
        if !read_some(stream, &mut buffer, MAX_HEAD + 4)? {
            return Err(if buffer.is_empty() {
                HttpError::Gone
            } else {
                bad("the request ended inside its head")
            });
        }
    };
    let mut request = parse_head(&buffer[..head_end])?;
    let length = content_length(&request)?;
    if length > max_body {
        return Err(HttpError::Status(413, "the request body is too large"));
    }
    let mut body = buffer.split_off(head_end + 4);
    let body_start = Instant::now();
    while body.len() < length {
        if body_start.elapsed() > BODY_DEADLINE {
            return Err(HttpError::Status(408, "the request body took too long"));
        }
        if !read_some(stream, &mut body, length)? {
            return Err(bad("the request ended inside its body"));
        }
    }
    body.truncate(length);
    request.body = body;
    Ok(request)
}

/// Reads what is there (at most up to `limit` bytes in `buffer`); false at the end of the
/// stream. A timeout is a 408.
fn read_some(
    stream: &mut impl Read,
    buffer: &mut Vec<u8>,
    limit: usize,
) -> Result<bool, HttpError> {
    let mut chunk = [0u8; 4096];
    let room = limit.saturating_sub(buffer.len()).clamp(1, chunk.len());
    loop {
        return match stream.read(&mut chunk[..room]) {
            Ok(0) => Ok(false),
            Ok(n) => {
                buffer.extend_from_slice(&chunk[..n]);
                Ok(true)
            }
            Err(err) if err.kind() == io::ErrorKind::Interrupted => continue,
            Err(err)
                if matches!(
                    err.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                ) =>
            {
                Err(HttpError::Status(408, "the request took too long"))
            }
            Err(_) => Err(HttpError::Gone),
        };
    }
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// Parses the request line and the headers (the head without its final blank line).
fn parse_head(head: &[u8]) -> Result<Request, HttpError> {
    // Visible ASCII, spaces and tabs only: no control characters, no bytes above 0x7f.
    let printable = |b: &u8| (0x20..0x7f).contains(b) || *b == b'\t';
    let text = std::str::from_utf8(head).map_err(|_| bad("the request head is not ASCII"))?;
    let mut lines = text.split("\r\n");
    let line = lines.next().unwrap_or("");
    if !line.bytes().all(|b| (0x21..0x7f).contains(&b) || b == b' ') {
        return Err(bad(
            "the request line holds a control or non-ASCII character",
        ));
    }
    let parts: Vec<&str> = line.split(' ').collect();
    let [method, target, version] = parts[..] else {
        return Err(bad("the request line is not METHOD TARGET VERSION"));
    };
    let method = match method {
        "GET" => Method::Get,
        "HEAD" => Method::Head,
        "POST" => Method::Post,
        m if !m.is_empty() && m.bytes().all(|b| b.is_ascii_uppercase()) => {
            return Err(HttpError::Status(405, "the method is not allowed"))
        }
        _ => return Err(bad("the method is not a token")),
    };
    if version != "HTTP/1.1" && version != "HTTP/1.0" {
        return Err(HttpError::Status(
            505,
            "only HTTP/1.0 and HTTP/1.1 are served",
        ));
    }
    if !target.starts_with('/') || target.len() > MAX_TARGET {
        return Err(bad("the request target is not an absolute path"));
    }
    let (path, query) = target.split_once('?').unwrap_or((target, ""));
    let mut headers = Vec::new();
    for line in lines {
        if headers.len() == MAX_HEADERS {
            return Err(HttpError::Status(431, "too many request headers"));
        }
        let (name, value) = line
            .split_once(':')
            .ok_or(bad("a header line has no colon"))?;
        let token = |b: u8| b.is_ascii_alphanumeric() || b"!#$%&'*+-.^_`|~".contains(&b);
        if name.is_empty() || !name.bytes().all(token) || !value.as_bytes().iter().all(printable) {
            return Err(bad("a header line is malformed"));
        }
        headers.push((name.to_ascii_lowercase(), value.trim().to_string()));
    }
    Ok(Request {
        method,
        path: path.to_string(),
        query: parse_query(query)?,
        headers,
        body: Vec::new(),
    })
}

/// The `Content-Length` (0 when absent); chunked bodies are not served.
fn content_length(request: &Request) -> Result<usize, HttpError> {
    if request.header("transfer-encoding").is_some() {
        return Err(HttpError::Status(501, "transfer encodings are not served"));
    }
    let mut lengths = request
        .headers
        .iter()
        .filter(|(n, _)| n == "content-length");
    let length = match (lengths.next(), lengths.next()) {
        (None, _) => return Ok(0),
        (Some((_, value)), None) => value,
        (Some(_), Some(_)) => return Err(bad("Content-Length is given twice")),
    };
    if length.is_empty() || length.len() > 12 || !length.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad("Content-Length is not a number"));
    }
    length
        .parse()
        .map_err(|_| bad("Content-Length is not a number"))
}

/// `a=1&b=x%2Cy` as pairs, values percent-decoded (to UTF-8; anything else is a 400).
fn parse_query(query: &str) -> Result<Vec<(String, String)>, HttpError> {
    query
        .split('&')
        .filter(|pair| !pair.is_empty())
        .map(|pair| {
            let (name, value) = pair.split_once('=').unwrap_or((pair, ""));
            Ok((decode(name)?, decode(value)?))
        })
        .collect()
}

fn decode(text: &str) -> Result<String, HttpError> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'%' => {
                let hex = text
                    .get(i + 1..i + 3)
                    .ok_or(bad("a broken percent escape"))?;
                let byte =
                    u8::from_str_radix(hex, 16).map_err(|_| bad("a broken percent escape"))?;
                out.push(byte);
                i += 3;
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            b => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8(out).map_err(|_| bad("a query value is not UTF-8"))
}

/// A response to write.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Response {
    pub status: u16,
    pub content_type: &'static str,
    pub body: Vec<u8>,
    pub headers: Vec<(&'static str, String)>,
}

impl Response {
    pub fn new(status: u16, content_type: &'static str, body: impl Into<Vec<u8>>) -> Response {
        Response {
            status,
            content_type,
            body: body.into(),
            headers: Vec::new(),
        }
    }

    /// A plain-text error (or other) status with its message.
    pub fn text(status: u16, message: &str) -> Response {
        Response::new(status, "text/plain; charset=utf-8", format!("{message}\n"))
    }

    pub fn with_header(mut self, name: &'static str, value: impl Into<String>) -> Response {
        self.headers.push((name, value.into()));
        self
    }
}

/// The reason phrase of a status.
pub fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        204 => "No Content",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        409 => "Conflict",
        413 => "Content Too Large",
        421 => "Misdirected Request",
        431 => "Request Header Fields Too Large",
        501 => "Not Implemented",
        503 => "Service Unavailable",
        505 => "HTTP Version Not Supported",
        _ => "Error",
    }
}

/// The status line and headers every response carries (the connection closes after it).
pub fn head(
    status: u16,
    content_type: &str,
    length: Option<usize>,
    extra: &[(&str, String)],
) -> String {
    let mut head = format!(
        "HTTP/1.1 {status} {}\r\nContent-Type: {content_type}\r\nCache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nReferrer-Policy: no-referrer\r\n\
         Cross-Origin-Resource-Policy: same-origin\r\nConnection: close\r\n",
        reason(status)
    );
    if let Some(length) = length {
        head.push_str(&format!("Content-Length: {length}\r\n"));
    }
    for (name, value) in extra {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    head.push_str("\r\n");
    head
}

/// Writes `response` (without its body for a HEAD request).
pub fn write_response(
    stream: &mut impl Write,
    response: &Response,
    with_body: bool,
) -> io::Result<()> {
    let head = head(
        response.status,
        response.content_type,
        Some(response.body.len()),
        &response.headers,
    );
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(&response.body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(bytes: &[u8]) -> Result<Request, HttpError> {
        read_request(&mut &bytes[..], 1024)
    }

    #[test]
    fn a_request_is_parsed_with_its_query_and_headers() {
        let r = read(
            b"GET /api/view?from=1%2C2,3&w=4 HTTP/1.1\r\nHost: 127.0.0.1:80\r\nX-A:  b \r\n\r\n",
        )
        .unwrap();
        assert_eq!((r.method, r.path.as_str()), (Method::Get, "/api/view"));
        assert_eq!(r.param("from"), Some("1,2,3"));
        assert_eq!(r.param("w"), Some("4"));
        assert_eq!(r.header("host"), Some("127.0.0.1:80"));
        assert_eq!(r.header("x-a"), Some("b"));
        let post = read(b"POST /r HTTP/1.1\r\nHost: h\r\nContent-Length: 3\r\n\r\nabcdef").unwrap();
        assert_eq!(post.body, b"abc");
    }

    #[test]
    fn malformed_or_oversized_requests_get_their_status() {
        let status = |bytes: &[u8]| match read(bytes) {
            Err(HttpError::Status(code, _)) => code,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            status(b"GET / HTTP/1.1\r\nHost: h\r\n"),
            400,
            "no blank line"
        );
        assert_eq!(status(b"GET /\r\n\r\n"), 400);
        assert_eq!(status(b"GET  / HTTP/1.1\r\n\r\n"), 400);
        assert_eq!(status(b"get / HTTP/1.1\r\n\r\n"), 400);
        assert_eq!(status(b"DELETE / HTTP/1.1\r\n\r\n"), 405);
        assert_eq!(status(b"GET / HTTP/2.0\r\n\r\n"), 505);
        assert_eq!(status(b"GET ../etc/passwd HTTP/1.1\r\n\r\n"), 400);
        assert_eq!(status(b"GET /\x01 HTTP/1.1\r\n\r\n"), 400);
        assert_eq!(status(b"GET / HTTP/1.1\r\nBad Header: x\r\n\r\n"), 400);
        assert_eq!(status(b"GET / HTTP/1.1\r\nX: \x7f\r\n\r\n"), 400);
        assert_eq!(status(b"GET /?a=%zz HTTP/1.1\r\n\r\n"), 400);
        let long = format!("GET /{} HTTP/1.1\r\n\r\n", "a".repeat(MAX_HEAD));
        assert_eq!(status(long.as_bytes()), 431);
        let many = format!(
            "GET / HTTP/1.1\r\n{}\r\n",
            "A: b\r\n".repeat(MAX_HEADERS + 1)
        );
        assert_eq!(status(many.as_bytes()), 431);
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nContent-Length: 2000\r\n\r\n"),
            413
        );
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n"),
            400
        );
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"),
            501
        );
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nContent-Length: 5\r\n\r\nab"),
            400
        );
        assert_eq!(read(b""), Err(HttpError::Gone));
    }
}
