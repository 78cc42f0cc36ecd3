//! Who may talk to the server: a request is answered only when its `Host` names the server
//! itself (a loopback name or address with its port), and when it carries an `Origin`, only
//! when that is the server's own. A page elsewhere that rebinds its own domain name to 127.0.0.1
//! (DNS rebinding) still sends its own name as `Host`, so it is refused. Bound beyond loopback
//! (an explicit flag), an IP address literal with the port is accepted as `Host` too, as a name
//! can be rebound and an address cannot.

use std::net::{IpAddr, SocketAddr};

/// The checks for a server listening on one address.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Guard {
    address: SocketAddr,
}

impl Guard {
    pub fn new(address: SocketAddr) -> Guard {
        Guard { address }
    }

    /// The address the server listens on.
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// Whether a `Host` header value names this server.
    pub fn host_ok(&self, host: &str) -> bool {
        let Some((name, port)) = split_host(host) else {
            return false;
        };
        if port != self.address.port() {
            return false;
        }
        if name.eq_ignore_ascii_case("localhost") {
            return true;
        }
        let Ok(ip) = name
            .trim_start_matches('[')
            .trim_end_matches(']')
            .parse::<IpAddr>()
        else {
            return false;
        };
        let bracketed = name.starts_with('[') && name.ends_with(']');
        if ip.is_ipv6() != bracketed {
            return false;
        }
        // 0.0.0.0 or [::] names no host, even on a server listening on every interface.
        if ip.is_unspecified() {
            return false;
        }
        let listening = self.address.ip();
        ip == listening || ip.is_loopback() || !listening.is_loopback()
    }

    /// Whether an `Origin` header value is this server's own (`http://` and a `Host` it
    /// accepts).
    pub fn origin_ok(&self, origin: &str) -> bool {
        origin
            .strip_prefix("http://")
            .is_some_and(|host| self.host_ok(host))
    }
}

/// `name:port` (the name may be a bracketed IPv6 address) as its parts; the port is required.
fn split_host(host: &str) -> Option<(&str, u16)> {
    let (name, port) = host.rsplit_once(':')?;
    if name.is_empty() || port.is_empty() || !port.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    if name.contains(':') && !(name.starts_with('[') && name.ends_with(']')) {
        return None;
    }
    Some((name, port.parse().ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_loopback_names_with_the_port_pass_on_a_loopback_server() {
        let g = Guard::new("127.0.0.1:8080".parse().unwrap());
        for ok in [
            "127.0.0.1:8080",
            "localhost:8080",
            "LOCALHOST:8080",
            "[::1]:8080",
        ] {
            assert!(g.host_ok(ok), "{ok}");
        }
        for refused in [
            "evil.example:8080",
            "127.0.0.1.nip.io:8080",
            "127.0.0.1:8081",
            "127.0.0.1",
            "localhost",
            "10.0.0.1:8080",
            "[::1:8080",
            "::1:8080",
            "127.0.0.1:",
            "",
            ":8080",
        ] {
            assert!(!g.host_ok(refused), "{refused}");
        }
        assert!(g.origin_ok("http://localhost:8080"));
        assert!(!g.origin_ok("http://evil.example:8080"));
        assert!(!g.origin_ok("https://localhost:8080"));
        assert!(!g.origin_ok("null"));
    }

    #[test]
    fn a_server_bound_beyond_loopback_takes_addresses_but_never_names() {
        let g = Guard::new("0.0.0.0:9000".parse().unwrap());
        assert!(g.host_ok("192.168.1.20:9000"));
        assert!(g.host_ok("127.0.0.1:9000"));
        assert!(!g.host_ok("0.0.0.0:9000"));
        assert!(!g.host_ok("myhost.lan:9000"));
    }
}
