//! A store on a PostgreSQL server, named by a `postgres://` URL where a
//! store file's path is accepted, and the credentials it connects with.
//!
//! Credentials come, in libpq's order, from the URL, then `PGPASSWORD`,
//! then the service file entry `PGSERVICE` names, then the password file
//! (`PGPASSFILE`, else `~/.pgpass`). A password is never printed: every
//! message shows the URL through [`ServerUrl::redacted`].

use std::path::{Path, PathBuf};
use std::str::FromStr;

use super::server_tls::{Connector, TlsSettings};

/// A `postgres://` or `postgresql://` URL.
#[derive(Clone, PartialEq, Eq)]
pub struct ServerUrl {
    text: String,
}

/// The URL is secret; even `{:?}` shows it redacted.
impl std::fmt::Debug for ServerUrl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ServerUrl({})", self.redacted())
    }
}

impl std::fmt::Display for ServerUrl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.redacted())
    }
}

impl ServerUrl {
    /// The URL a store argument names, `None` for a file path.
    pub fn from_store_arg(path: &Path) -> Option<ServerUrl> {
        let text = path.to_str()?;
        is_server_url(text).then(|| ServerUrl {
            text: text.to_owned(),
        })
    }

    /// The URL with its password (in the user part or a `password=`
    /// parameter) replaced by `***`.
    pub fn redacted(&self) -> String {
        redact(&self.text)
    }

    /// The connection settings: the URL's, completed from the environment.
    #[cfg(test)]
    pub(crate) fn config(&self) -> Result<postgres::Config, String> {
        Ok(self.settings()?.0)
    }

    /// The connection settings and what connects with them (in the clear
    /// or over TLS, as `sslmode` asks); reads the root certificates.
    pub(crate) fn connection(&self) -> Result<(postgres::Config, Connector), String> {
        let (config, tls) = self.settings()?;
        Ok((config, tls.connector()?))
    }

    fn settings(&self) -> Result<(postgres::Config, TlsSettings), String> {
        // The client library knows no `verify-ca`, `verify-full` nor
        // `sslrootcert`: the TLS parameters are taken out and applied here.
        let (without_tls, url_mode, url_root_cert) = take_tls_parameters(&self.text);
        let mut config = postgres::Config::from_str(&without_tls)
            .map_err(|err| format!("invalid PostgreSQL URL {}: {err}", self.redacted()))?;
        let env = |name: &str| std::env::var(name).ok().filter(|it| !it.is_empty());
        let service = match env("PGSERVICE") {
            Some(name) => service_entry(&name)?,
            None => Vec::new(),
        };
        let from_service = |key: &str| {
            service
                .iter()
                .find(|(it, _)| it == key)
                .map(|(_, value)| value.clone())
        };
        if config.get_hosts().is_empty() {
            let host = env("PGHOST")
                .or_else(|| from_service("host"))
                .unwrap_or_else(|| "localhost".to_owned());
            if host.starts_with('/') {
                config.host_path(host);
            } else {
                config.host(&host);
            }
        }
        if config.get_ports().is_empty() {
            if let Some(port) = env("PGPORT").or_else(|| from_service("port")) {
                let port = port.parse().map_err(|_| {
                    format!("port `{port}` (PGPORT or the service file) is not a number")
                })?;
                config.port(port);
            }
        }
        if config.get_connect_timeout().is_none() {
            if let Some(seconds) =
                env("PGCONNECT_TIMEOUT").or_else(|| from_service("connect_timeout"))
            {
                let seconds: u64 = seconds.parse().map_err(|_| {
                    format!(
                        "connect_timeout `{seconds}` (PGCONNECT_TIMEOUT or the service file) is not a whole number of seconds"
                    )
                })?;
                // 0 is libpq's "no limit": the default wait stands.
                if seconds > 0 {
                    config.connect_timeout(std::time::Duration::from_secs(seconds));
                }
            }
        }
        if config.get_user().is_none() {
            let user = env("PGUSER")
                .or_else(|| from_service("user"))
                .or_else(|| env("USER"))
                .ok_or_else(|| {
                    format!(
                        "{}: no user name (in the URL, PGUSER or PGSERVICE)",
                        self.redacted()
                    )
                })?;
            config.user(&user);
        }
        if config.get_dbname().is_none() {
            if let Some(dbname) = env("PGDATABASE").or_else(|| from_service("dbname")) {
                config.dbname(&dbname);
            }
        }
        if config.get_password().is_none() {
            let password = env("PGPASSWORD")
                .or_else(|| from_service("password"))
                .or_else(|| password_file_entry(&config));
            if let Some(password) = password {
                config.password(password);
            }
        }
        let tls =
            TlsSettings::from_sources(url_mode.as_deref(), url_root_cert.as_deref(), &from_service)
                .map_err(|err| format!("{}: {err}", self.redacted()))?;
        config.ssl_mode(tls.client_mode());
        config.application_name("pddl-refine");
        Ok((config, tls))
    }
}

/// The URL without its `sslmode` and `sslrootcert` parameters, and their
/// values (percent-decoded; the last one of each counts, as libpq's).
fn take_tls_parameters(text: &str) -> (String, Option<String>, Option<String>) {
    let Some((head, query)) = text.split_once('?') else {
        return (text.to_owned(), None, None);
    };
    let (mut mode, mut root_cert) = (None, None);
    let mut kept = Vec::new();
    for parameter in query.split('&') {
        match parameter.split_once('=') {
            Some(("sslmode", value)) => mode = Some(percent_decode(value)),
            Some(("sslrootcert", value)) => root_cert = Some(percent_decode(value)),
            _ => kept.push(parameter),
        }
    }
    let res = if kept.is_empty() {
        head.to_owned()
    } else {
        format!("{head}?{}", kept.join("&"))
    };
    (res, mode, root_cert)
}

/// `%XX` escapes decoded (a malformed one is kept as it is).
fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut res = Vec::with_capacity(bytes.len());
    let mut idx = 0;
    while idx < bytes.len() {
        let hex = |at: usize| {
            bytes
                .get(at)
                .and_then(|it| char::from(*it).to_digit(16))
                .map(|it| it as u8)
        };
        match (bytes[idx], hex(idx + 1), hex(idx + 2)) {
            (b'%', Some(high), Some(low)) => {
                res.push(high * 16 + low);
                idx += 3;
            }
            (byte, _, _) => {
                res.push(byte);
                idx += 1;
            }
        }
    }
    String::from_utf8_lossy(&res).into_owned()
}

/// Whether a store argument names a server rather than a file.
pub fn is_server_url(text: &str) -> bool {
    text.starts_with("postgres://") || text.starts_with("postgresql://")
}

/// `text` with any password in it replaced by `***`: the one in
/// `scheme://user:password@host` and any `password=` parameter.
pub fn redact(text: &str) -> String {
    let mut res = text.to_owned();
    if let Some(scheme_end) = res.find("://") {
        let authority_start = scheme_end + 3;
        let authority_end = res[authority_start..]
            .find(['/', '?'])
            .map_or(res.len(), |it| authority_start + it);
        if let Some(at) = res[authority_start..authority_end].rfind('@') {
            let userinfo = authority_start..authority_start + at;
            if let Some(colon) = res[userinfo.clone()].find(':') {
                res.replace_range(userinfo.start + colon + 1..userinfo.end, "***");
            }
        }
    }
    let mut search_from = 0;
    while let Some(found) = res[search_from..].find("password=") {
        let value_start = search_from + found + "password=".len();
        let value_end = res[value_start..]
            .find(['&', ' '])
            .map_or(res.len(), |it| value_start + it);
        res.replace_range(value_start..value_end, "***");
        search_from = value_start + 3;
    }
    res
}

/// The `key=value` lines of section `[name]` of the service file
/// (`PGSERVICEFILE`, else `~/.pg_service.conf`, else
/// `PGSYSCONFDIR/pg_service.conf`).
fn service_entry(name: &str) -> Result<Vec<(String, String)>, String> {
    let candidates: Vec<PathBuf> = [
        std::env::var_os("PGSERVICEFILE").map(PathBuf::from),
        home().map(|it| it.join(".pg_service.conf")),
        std::env::var_os("PGSYSCONFDIR").map(|it| PathBuf::from(it).join("pg_service.conf")),
    ]
    .into_iter()
    .flatten()
    .collect();
    for path in &candidates {
        let Ok(text) = std::fs::read_to_string(path) else {
            continue;
        };
        let mut in_section = false;
        let mut res = Vec::new();
        for line in text.lines().map(str::trim) {
            if line.starts_with('[') && line.ends_with(']') {
                in_section = &line[1..line.len() - 1] == name;
            } else if in_section && !line.starts_with('#') {
                if let Some((key, value)) = line.split_once('=') {
                    res.push((key.trim().to_owned(), value.trim().to_owned()));
                }
            }
        }
        if !res.is_empty() {
            return Ok(res);
        }
    }
    Err(format!(
        "PGSERVICE names service `{name}`, which no service file defines (looked in {})",
        candidates
            .iter()
            .map(|it| it.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

fn home() -> Option<PathBuf> {
    std::env::var_os("HOME").map(PathBuf::from)
}

/// The password of the first matching `host:port:database:user:password`
/// line of the password file; like libpq, a file others can read is ignored.
fn password_file_entry(config: &postgres::Config) -> Option<String> {
    let path = std::env::var_os("PGPASSFILE")
        .map(PathBuf::from)
        .or_else(|| home().map(|it| it.join(".pgpass")))?;
    let metadata = std::fs::metadata(&path).ok()?;
    {
        use std::os::unix::fs::PermissionsExt;
        if metadata.permissions().mode() & 0o077 != 0 {
            eprintln!(
                "warning: password file {} is readable by others; ignored (chmod 0600 it)",
                path.display()
            );
            return None;
        }
    }
    let text = std::fs::read_to_string(&path).ok()?;
    let host = match config.get_hosts().first() {
        Some(postgres::config::Host::Tcp(host)) => host.clone(),
        Some(postgres::config::Host::Unix(path)) => path.display().to_string(),
        None => "localhost".to_owned(),
    };
    let port = config
        .get_ports()
        .first()
        .copied()
        .unwrap_or(5432)
        .to_string();
    let user = config.get_user().unwrap_or_default();
    let dbname = config.get_dbname().unwrap_or(user);
    let wanted = [host.as_str(), port.as_str(), dbname, user];
    text.lines()
        .filter(|line| !line.trim_start().starts_with('#'))
        .find_map(|line| {
            let fields = split_pgpass(line);
            if fields.len() != 5 {
                return None;
            }
            let matches = fields[..4]
                .iter()
                .zip(wanted)
                .all(|(field, want)| field == "*" || field == want);
            matches.then(|| fields[4].clone())
        })
}

/// Splits a password file line at `:`, with `\:` and `\\` escaped.
fn split_pgpass(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut chars = line.chars();
    while let Some(it) = chars.next() {
        match it {
            '\\' => {
                if let Some(next) = chars.next() {
                    fields.last_mut().expect("never empty").push(next);
                }
            }
            ':' => fields.push(String::new()),
            other => fields.last_mut().expect("never empty").push(other),
        }
    }
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passwords_are_redacted_in_the_user_part_and_in_parameters() {
        assert_eq!(
            redact("postgres://robot:s3cret@db.local:5432/kitchen"),
            "postgres://robot:***@db.local:5432/kitchen"
        );
        assert_eq!(
            redact("postgresql://robot@db/kitchen?password=s3cret&sslmode=require"),
            "postgresql://robot@db/kitchen?password=***&sslmode=require"
        );
        assert_eq!(
            redact("postgres://robot@db/kitchen"),
            "postgres://robot@db/kitchen"
        );
        let url = ServerUrl::from_store_arg(Path::new("postgres://a:b%40c@h/d")).unwrap();
        assert!(!format!("{url} {url:?}").contains("b%40c"));
    }

    #[test]
    fn password_file_lines_split_on_unescaped_colons() {
        assert_eq!(
            split_pgpass(r"db:5432:*:robot:pa\:ss\\word"),
            ["db", "5432", "*", "robot", r"pa:ss\word"]
        );
    }

    #[test]
    fn a_file_path_is_not_a_server() {
        assert!(ServerUrl::from_store_arg(Path::new("exp.db")).is_none());
        assert!(ServerUrl::from_store_arg(Path::new("./postgres://x")).is_none());
    }
}
