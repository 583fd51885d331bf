//! A small argument reader shared by the subcommands (no parser dependency: the commands are few
//! and their flags simple).

use std::fmt::Display;

#[derive(Debug)]
pub enum CliError {
    /// The command line is wrong: exit 2.
    Usage(String),
    /// The command ran and failed (bad file, bad data): exit 1.
    Failed(String),
}

impl From<stride_core::Error> for CliError {
    fn from(e: stride_core::Error) -> Self {
        CliError::Failed(e.to_string())
    }
}

pub type CliResult<T = ()> = Result<T, CliError>;

/// Positional arguments and `--flag [value]` options of one subcommand.
#[derive(Debug, Default)]
pub struct Args {
    pub positional: Vec<String>,
    options: Vec<(String, Option<String>)>,
}

impl Args {
    /// Splits `args`; `value_flags` lists the flags that take a value (`-o`, `--seed`).
    pub fn parse(args: &[String], value_flags: &[&str], switch_flags: &[&str]) -> CliResult<Args> {
        let mut out = Args::default();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if value_flags.contains(&a.as_str()) {
                let v = it
                    .next()
                    .ok_or_else(|| CliError::Usage(format!("{a} needs a value")))?;
                out.options.push((a.clone(), Some(v.clone())));
            } else if switch_flags.contains(&a.as_str()) {
                out.options.push((a.clone(), None));
            } else if a.starts_with('-') && a.len() > 1 {
                return Err(CliError::Usage(format!("unknown option '{a}'")));
            } else {
                out.positional.push(a.clone());
            }
        }
        Ok(out)
    }

    pub fn has(&self, flag: &str) -> bool {
        self.options.iter().any(|(f, _)| f == flag)
    }

    pub fn value(&self, flag: &str) -> Option<&str> {
        self.options
            .iter()
            .rev()
            .find(|(f, _)| f == flag)
            .and_then(|(_, v)| v.as_deref())
    }

    /// Every value given for a flag that may be repeated (`--source A --source B`), in order.
    pub fn values(&self, flag: &str) -> Vec<&str> {
        self.options
            .iter()
            .filter(|(f, _)| f == flag)
            .filter_map(|(_, v)| v.as_deref())
            .collect()
    }

    /// A flag's value parsed as `T`, or `default` when absent.
    pub fn parsed<T: std::str::FromStr>(&self, flag: &str, default: T) -> CliResult<T>
    where
        T::Err: Display,
    {
        match self.value(flag) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|e| CliError::Usage(format!("{flag} {v}: {e}"))),
        }
    }
}

/// Reads a whole file, with the path in the message on failure.
pub fn read_text(path: &str) -> CliResult<String> {
    std::fs::read_to_string(path).map_err(|e| CliError::Failed(format!("cannot read {path}: {e}")))
}

/// Writes one line to standard output. A closed pipe (`stride … | head`) ends the program
/// quietly instead of panicking as `println!` does.
pub fn write_line(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    if out.write_fmt(args).and_then(|()| out.write_all(b"\n")).is_err() {
        std::process::exit(0);
    }
}

/// `println!` for the subcommands, through [`write_line`].
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cmd::args::write_line(format_args!($($arg)*))
    };
}
