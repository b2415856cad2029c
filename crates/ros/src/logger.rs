//! Log lines on stderr: `LEVEL: message`. Our own records from info up,
//! from debug with `--verbose`. roslibrust's only with `--verbose` (from
//! warnings up): it reports at error level what the node expects and
//! retries (a service without provider, an unregistration refused by a
//! master that is gone), and our own lines already say it.

use log::{Level, LevelFilter, Log, Metadata, Record};

struct Stderr {
    own: LevelFilter,
    others: LevelFilter,
}

impl Log for Stderr {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        let target = metadata.target();
        let own = target == "ros" || target.starts_with("ros::");
        metadata.level() <= if own { self.own } else { self.others }
    }

    fn log(&self, record: &Record<'_>) {
        if !self.enabled(record.metadata()) {
            return;
        }
        let level = match record.level() {
            Level::Error => "error",
            Level::Warn => "warning",
            Level::Info => "info",
            Level::Debug => "debug",
            Level::Trace => "trace",
        };
        eprintln!("{level}: {}", record.args());
    }

    fn flush(&self) {}
}

/// Installs the logger (once per process; a second call changes nothing).
pub fn init(verbose: bool) {
    let (own, others) = if verbose {
        (LevelFilter::Debug, LevelFilter::Warn)
    } else {
        (LevelFilter::Info, LevelFilter::Off)
    };
    if log::set_boxed_logger(Box::new(Stderr { own, others })).is_ok() {
        log::set_max_level(own.max(others));
    }
}
