//! The real `cfplan serve` binary as a child process: the command, the child killed however the
//! test ends, the URL it prints once it listens, and its exit (for the tests of the binary:
//! server, tls, crash_loop).

use std::io::BufRead;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_cfplan");

/// How long a server may take to print its URL or to exit.
const WAIT: Duration = Duration::from_secs(30);

/// `cfplan serve --addr 127.0.0.1:0`, without a token (`CFPLAN_TOKEN` removed), warnings
/// only, stdout piped (the URL is read from it) and stderr dropped. Add `--db`, flags or
/// environment before [`ServeChild::spawn`].
pub fn serve_command() -> Command {
    let mut c = Command::new(BIN);
    c.args(["serve", "--addr", "127.0.0.1:0"])
        .env_remove("CFPLAN_TOKEN")
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    c
}

/// A `cfplan serve` child, killed and reaped however the test ends.
pub struct ServeChild(pub Child);

impl ServeChild {
    /// Spawns `command` (a [`serve_command`]).
    pub fn spawn(command: &mut Command) -> Self {
        Self(command.spawn().expect("cfplan serve starts"))
    }

    /// The URL (`http://…` or `https://…`) the server prints once it listens; `None` when it
    /// exits first or prints none within 30 s. Its output (logs may come first) is read to the
    /// end by a thread, so that no later write finds a closed pipe.
    pub fn url(&mut self) -> Option<String> {
        let stdout = self.0.stdout.take()?;
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                let url = line
                    .split_whitespace()
                    .find(|w| w.starts_with("http://") || w.starts_with("https://"));
                if let Some(url) = url {
                    let _ = tx.send(url.to_owned());
                }
            }
        });
        rx.recv_timeout(WAIT).ok()
    }

    /// Waits (30 s at most) for the process to end by itself; panics if it does not.
    pub fn exit(&mut self) -> ExitStatus {
        let started = Instant::now();
        while started.elapsed() < WAIT {
            if let Some(status) = self.0.try_wait().expect("wait") {
                return status;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.0.kill();
        panic!("the server did not exit within {WAIT:?}");
    }
}

impl Drop for ServeChild {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}
