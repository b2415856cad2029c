//! TLS to a PostgreSQL server, as libpq's `sslmode` and `sslrootcert` ask
//! for it (the URL's parameters, else `PGSSLMODE` / `PGSSLROOTCERT`, else
//! the service file's entries; the default is libpq's `prefer`):
//!
//! | sslmode | encrypted | the server's certificate |
//! |---|---|---|
//! | `disable` | never | - |
//! | `allow` | only if the server refuses a plain connection | not checked |
//! | `prefer` | if the server offers TLS | not checked |
//! | `require` | always | not checked, unless a root certificate is there (then as `verify-ca`) |
//! | `verify-ca` | always | signed by `sslrootcert` |
//! | `verify-full` | always | signed by `sslrootcert` and naming the host connected to |
//!
//! `sslrootcert` is a PEM file (default `~/.postgresql/root.crt`) or
//! `system` for the system's trusted roots. The connector is
//! `postgres-native-tls` (OpenSSL on Linux): it is the TLS crate of the
//! `postgres` client's own repository, and OpenSSL is what libpq and the
//! server use, so the same certificate files and checks apply.

use std::path::PathBuf;

/// How a connection to the server is encrypted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SslMode {
    Disable,
    Allow,
    Prefer,
    Require,
    VerifyCa,
    VerifyFull,
}

impl SslMode {
    fn parse(text: &str, origin: &str) -> Result<SslMode, String> {
        Ok(match text {
            "disable" => SslMode::Disable,
            "allow" => SslMode::Allow,
            "prefer" => SslMode::Prefer,
            "require" => SslMode::Require,
            "verify-ca" => SslMode::VerifyCa,
            "verify-full" => SslMode::VerifyFull,
            other => {
                return Err(format!(
                    "sslmode `{other}` ({origin}) is not one of disable, allow, prefer, \
                     require, verify-ca, verify-full"
                ))
            }
        })
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            SslMode::Disable => "disable",
            SslMode::Allow => "allow",
            SslMode::Prefer => "prefer",
            SslMode::Require => "require",
            SslMode::VerifyCa => "verify-ca",
            SslMode::VerifyFull => "verify-full",
        }
    }
}

/// Where the root certificates come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum RootCert {
    /// A PEM file of one or more certificates.
    File(PathBuf),
    /// The system's trusted roots (`sslrootcert=system`).
    System,
}

/// The TLS settings of a connection, before the certificates are read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct TlsSettings {
    pub(crate) mode: SslMode,
    /// Named (in the URL, the environment or the service file), or the
    /// default file when it exists.
    pub(crate) root_cert: Option<RootCert>,
}

impl TlsSettings {
    /// The settings from their sources, in libpq's order: the URL's
    /// parameters, the environment, the service file.
    pub(crate) fn from_sources(
        url_mode: Option<&str>,
        url_root_cert: Option<&str>,
        service: &dyn Fn(&str) -> Option<String>,
    ) -> Result<TlsSettings, String> {
        let env = |name: &str| std::env::var(name).ok().filter(|it| !it.is_empty());
        let mode = match (url_mode, env("PGSSLMODE"), service("sslmode")) {
            (Some(mode), _, _) => SslMode::parse(mode, "in the URL")?,
            (None, Some(mode), _) => SslMode::parse(&mode, "PGSSLMODE")?,
            (None, None, Some(mode)) => SslMode::parse(&mode, "in the service file")?,
            (None, None, None) => SslMode::Prefer,
        };
        let named = url_root_cert
            .map(str::to_owned)
            .or_else(|| env("PGSSLROOTCERT"))
            .or_else(|| service("sslrootcert"));
        let root_cert = match named {
            Some(text) if text == "system" => Some(RootCert::System),
            Some(text) => Some(RootCert::File(PathBuf::from(text))),
            // libpq's default file counts only where it exists; for the
            // verifying modes its absence is an error below.
            None => default_root_cert().map(RootCert::File),
        };
        Ok(TlsSettings { mode, root_cert })
    }

    /// The connector these settings make; reads the root certificates.
    pub(crate) fn connector(&self) -> Result<Connector, String> {
        let verifying = matches!(self.mode, SslMode::VerifyCa | SslMode::VerifyFull);
        let mut builder = native_tls::TlsConnector::builder();
        match (&self.root_cert, self.mode) {
            (_, SslMode::Disable) => return Ok(Connector::Plain),
            // libpq: `require` with a root certificate verifies as verify-ca.
            (Some(root), SslMode::Require | SslMode::VerifyCa | SslMode::VerifyFull) => {
                if let RootCert::File(path) = root {
                    let pem = std::fs::read(path).map_err(|err| {
                        format!(
                            "root certificate file {} (sslrootcert): cannot read it: {err}",
                            path.display()
                        )
                    })?;
                    let certificates =
                        native_tls::Certificate::stack_from_pem(&pem).map_err(|err| {
                            format!(
                                "root certificate file {} (sslrootcert): not PEM certificates: {err}",
                                path.display()
                            )
                        })?;
                    if certificates.is_empty() {
                        return Err(format!(
                            "root certificate file {} (sslrootcert) holds no certificate",
                            path.display()
                        ));
                    }
                    // Only the named roots, as libpq trusts only them.
                    builder.disable_built_in_roots(true);
                    for certificate in certificates {
                        builder.add_root_certificate(certificate);
                    }
                }
                builder.danger_accept_invalid_hostnames(self.mode != SslMode::VerifyFull);
            }
            (None, _) if verifying => {
                return Err(format!(
                    "sslmode={} needs a root certificate to check the server's against: \
                     name a PEM file with sslrootcert= (or PGSSLROOTCERT; the default \
                     ~/.postgresql/root.crt does not exist), sslrootcert=system for the \
                     system's trusted roots, or use sslmode=require",
                    self.mode.name()
                ))
            }
            // allow, prefer, require without a root: encrypted, not checked.
            _ => {
                builder.danger_accept_invalid_certs(true);
                builder.danger_accept_invalid_hostnames(true);
            }
        }
        let connector = builder
            .build()
            .map_err(|err| format!("setting up TLS (sslmode={}): {err}", self.mode.name()))?;
        let tls = postgres_native_tls::MakeTlsConnector::new(connector);
        Ok(match self.mode {
            SslMode::Allow => Connector::Allow(tls),
            mode => Connector::Tls { tls, mode },
        })
    }

    /// The mode the client library negotiates with.
    pub(crate) fn client_mode(&self) -> postgres::config::SslMode {
        match self.mode {
            SslMode::Disable | SslMode::Allow => postgres::config::SslMode::Disable,
            SslMode::Prefer => postgres::config::SslMode::Prefer,
            SslMode::Require | SslMode::VerifyCa | SslMode::VerifyFull => {
                postgres::config::SslMode::Require
            }
        }
    }
}

fn default_root_cert() -> Option<PathBuf> {
    let path = PathBuf::from(std::env::var_os("HOME")?).join(".postgresql/root.crt");
    path.is_file().then_some(path)
}

/// What opens a connection: in the clear or over TLS.
#[derive(Clone)]
pub(crate) enum Connector {
    Plain,
    Tls {
        tls: postgres_native_tls::MakeTlsConnector,
        mode: SslMode,
    },
    /// libpq's `allow`: in the clear first, over TLS if the server refuses
    /// that.
    Allow(postgres_native_tls::MakeTlsConnector),
}

impl std::fmt::Debug for Connector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Connector::Plain => f.write_str("Plain"),
            Connector::Tls { mode, .. } => write!(f, "Tls({})", mode.name()),
            Connector::Allow(_) => f.write_str("Allow"),
        }
    }
}

impl Connector {
    /// Connects with `config` (whose `ssl_mode` is [`TlsSettings::client_mode`]).
    pub(crate) fn connect(
        &self,
        config: &postgres::Config,
    ) -> Result<postgres::Client, postgres::Error> {
        match self {
            Connector::Plain => config.connect(postgres::NoTls),
            Connector::Tls { tls, .. } => config.connect(tls.clone()),
            Connector::Allow(tls) => config.connect(postgres::NoTls).or_else(|plain_err| {
                let mut encrypted = config.clone();
                encrypted.ssl_mode(postgres::config::SslMode::Require);
                // The plain attempt's error is the one to report when
                // neither works: TLS was only the fallback.
                encrypted.connect(tls.clone()).map_err(|_| plain_err)
            }),
        }
    }

    /// A word on a failed connection's message where TLS explains it.
    pub(crate) fn explain(&self, message: &str, host: &str) -> Option<String> {
        let Connector::Tls { mode, .. } = self else {
            return None;
        };
        let lower = message.to_lowercase();
        let wrong_name =
            lower.contains("hostname mismatch") || lower.contains("ip address mismatch");
        if *mode == SslMode::VerifyFull && wrong_name {
            Some(format!(
                "sslmode=verify-full: the server's certificate does not name host `{host}`"
            ))
        } else if lower.contains("certificate verify failed") {
            Some(format!(
                "sslmode={}: the server's certificate is not signed by the root certificate \
                 (sslrootcert)",
                mode.name()
            ))
        } else if lower.contains("server does not support tls") {
            Some(format!(
                "sslmode={} needs TLS, which the server does not offer (its ssl setting is off)",
                mode.name()
            ))
        } else {
            None
        }
    }
}
