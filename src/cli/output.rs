//! Standard output for the subcommands: writes that report a closed pipe instead of
//! panicking (`println!` panics on EPIPE, so `cfplan demo | head -1` used to exit 101 and
//! leave its temporary database behind), and the check of an output folder before a run.

use std::fmt;
use std::io::{self, Write};
use std::path::Path;

/// Writes `args` and a newline to standard output. A closed stdout is an
/// [`io::ErrorKind::BrokenPipe`] error that the caller returns with `?`, so the subcommand
/// unwinds through its clean-up and `main` exits quietly (see [`is_broken_pipe`]).
pub fn line(args: fmt::Arguments<'_>) -> io::Result<()> {
    let mut out = io::stdout().lock();
    out.write_fmt(args)?;
    out.write_all(b"\n")
}

/// Writes `text` as it is (it carries its own newlines) to standard output.
pub fn text(text: &str) -> io::Result<()> {
    io::stdout().lock().write_all(text.as_bytes())
}

/// Whether `e` or one of its sources is a closed pipe.
pub fn is_broken_pipe(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut cur = Some(e);
    while let Some(err) = cur {
        if let Some(io) = err.downcast_ref::<io::Error>()
            && io.kind() == io::ErrorKind::BrokenPipe
        {
            return true;
        }
        cur = err.source();
    }
    false
}

/// The lines to print for an error: its message, then each source whose message the line
/// before does not already contain. thiserror messages often embed their source
/// (`"…: {0}"`), and printing the whole chain then showed one cause up to four times.
pub fn chain_lines(e: &(dyn std::error::Error + 'static)) -> Vec<String> {
    let mut lines = vec![e.to_string()];
    let mut source = e.source();
    while let Some(s) = source {
        let msg = s.to_string();
        let last = lines.last().map(String::as_str).unwrap_or_default();
        if !msg.is_empty() && !last.contains(msg.as_str()) {
            lines.push(msg);
        }
        source = s.source();
    }
    lines
}

/// Makes sure the output folder `out` exists and is writable before a long run starts, with
/// an error that names the path.
pub fn check_out_dir(out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let fail = |what: &str, e: io::Error| format!("--out {}: {what}: {e}", out.display());
    std::fs::create_dir_all(out).map_err(|e| fail("cannot create the folder", e))?;
    let probe = out.join(format!(".cfplan-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| fail("cannot write into the folder", e))?;
    std::fs::remove_file(&probe).map_err(|e| fail("cannot remove a probe file", e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("planning failed: {0}")]
    struct Outer(#[source] Inner);

    #[derive(Debug, thiserror::Error)]
    #[error("graph: {0}")]
    struct Inner(#[source] io::Error);

    #[derive(Debug, thiserror::Error)]
    #[error("the task could not be read")]
    struct Opaque(#[source] io::Error);

    #[test]
    fn a_cause_embedded_in_its_parent_message_is_printed_once() {
        let e = Outer(Inner(io::Error::other("disk on fire")));
        assert_eq!(
            chain_lines(&e),
            vec!["planning failed: graph: disk on fire"]
        );
    }

    #[test]
    fn a_cause_not_in_its_parent_message_is_printed() {
        let e = Opaque(io::Error::other("no such file"));
        assert_eq!(
            chain_lines(&e),
            vec!["the task could not be read", "no such file"]
        );
    }

    #[test]
    fn a_broken_pipe_is_found_below_other_errors() {
        let e = Opaque(io::Error::from(io::ErrorKind::BrokenPipe));
        assert!(is_broken_pipe(&e));
        assert!(!is_broken_pipe(&Opaque(io::Error::other("x"))));
    }

    #[test]
    fn an_unwritable_out_dir_is_named() {
        let file = std::env::temp_dir().join(format!("cfplan-out-check-{}", std::process::id()));
        std::fs::write(&file, b"a file, not a folder").unwrap();
        let err = check_out_dir(&file.join("sub")).unwrap_err().to_string();
        std::fs::remove_file(&file).unwrap();
        assert!(err.contains(&file.display().to_string()), "{err}");
    }
}
