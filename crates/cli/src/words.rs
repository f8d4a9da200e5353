//! Library errors in the command line's words: where a library says "give
//! the sampling rate", the command line names the flag that gives it.

use bodyvib_exposure::ExposureError;

/// `e` as one line for a command whose record rate flag is `rate_flag`
/// (`--fs` for `evaluate`, `--record-fs` for `simulate`).
pub fn exposure(e: &ExposureError, rate_flag: &str) -> String {
    match e {
        ExposureError::AmbiguousColumns {
            columns,
            positional,
        } => {
            let hint = if *positional {
                "--columns x,z (the channels' axes in order)"
            } else {
                "--columns x=ax,z=az"
            };
            format!(
                "cannot tell which column is which axis ({}): name them with --columns, e.g. {hint}",
                columns.join(", ")
            )
        }
        ExposureError::RateDisagrees {
            given_hz,
            file_hz,
            what,
        } => format!("{rate_flag} {given_hz} Hz disagrees with the {what} ({file_hz} Hz)"),
        ExposureError::NeedsSensitivity => {
            "an integer PCM WAV file needs --sensitivity (m/s² at full scale)".into()
        }
        ExposureError::NoTimeColumn { columns } => format!(
            "the file has no time column (`t` or `time`; its columns: {}): give the sampling rate with {rate_flag}",
            columns.join(", ")
        ),
        e => e.to_string(),
    }
}

/// The error and its causes as one line, `context: cause: …`, leaving out
/// a cause whose words the line already ends with (an error that wraps an
/// I/O error and also prints it), with over-long numbers compacted.
pub fn one_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain() {
        let text = cause.to_string().replace('\n', " ");
        if line.ends_with(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    compact_numbers(&line)
}

/// Numbers written out in more than 21 characters (Rust prints 1e300 as a
/// 1 and 300 zeros) in scientific form, `1e300`, keeping every digit that
/// tells (the shortest form that reads back the same value).
pub fn compact_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut run = String::new();
    let flush = |run: &mut String, out: &mut String| {
        match run.parse::<f64>() {
            Ok(v) if run.len() > 21 && v.is_finite() => out.push_str(&format!("{v:e}")),
            _ => out.push_str(run),
        }
        run.clear();
    };
    for c in text.chars() {
        if c.is_ascii_digit() || (c == '.' && !run.contains('.') && !run.is_empty()) {
            run.push(c);
        } else {
            flush(&mut run, &mut out);
            out.push(c);
        }
    }
    flush(&mut run, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_become_scientific_and_short_ones_stay() {
        let huge = format!("{}", 1e300);
        assert_eq!(huge.len(), 301);
        assert_eq!(
            compact_numbers(&format!("frequency {huge} Hz")),
            "frequency 1e300 Hz"
        );
        let tiny = format!("{}", 1.5e-40);
        assert_eq!(compact_numbers(&format!("rate {tiny}.")), "rate 1.5e-40.");
        let mode = format!("{}", 6.752372371178296e39);
        assert_eq!(compact_numbers(&mode), "6.752372371178296e39");
        for keep in [
            "1000 Hz",
            "line 12, column 3",
            "0.001",
            "1234567890.123456789",
            "v1.2.3",
        ] {
            assert_eq!(compact_numbers(keep), keep);
        }
    }

    /// An error that prints its source and also gives it as its source.
    #[derive(Debug)]
    struct Wrap(std::io::Error);

    impl std::fmt::Display for Wrap {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "{}", self.0)
        }
    }

    impl std::error::Error for Wrap {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn a_cause_already_said_is_not_said_twice() {
        let full = || std::io::Error::from(std::io::ErrorKind::StorageFull);
        let said = full().to_string();
        let err = anyhow::Error::new(Wrap(full())).context("/dev/full: cannot write");
        assert_eq!(one_line(&err), format!("/dev/full: cannot write: {said}"));
        let err = anyhow::Error::new(full()).context("out.csv: cannot write");
        assert_eq!(one_line(&err), format!("out.csv: cannot write: {said}"));
    }
}
