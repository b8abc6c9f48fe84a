//! `cdpr stream ROBOT [--stdin | --listen udp://HOST:PORT] …`: the real-time streaming mode.
//! The policy is the library's [`StreamController`]; this module reads messages (stdin lines
//! through a reader thread and a channel, or UDP datagrams), times each step and writes the
//! answers.

mod json;

use std::io::{BufRead, Read, Write};
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::sync::mpsc::{sync_channel, Receiver, RecvTimeoutError, SyncSender};
use std::time::{Duration, Instant};

use clap::Args;

use cdpr::cable::{CableModel, SagModel};
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::CoupledSettings;
use cdpr::stream::{MessageError, StreamAnswer, StreamController, StreamSettings, StreamStatus};

use super::ik::{parse_cable, parse_coupling};
use crate::args::TensionFlags;
use crate::error::{usage, CliError};

/// Longest accepted message (line or datagram), bytes.
const MAX_MESSAGE: usize = 65_536;

/// The safety policy, printed with `cdpr stream --help`.
const POLICY: &str = "\
Messages: one JSON object per line (stdin) or per datagram (UDP):
  {\"seq\": n, \"t\": seconds, \"pose\": [x, y, z, rx, ry, rz]}
Answers, one per message, in order (stdout line, or a datagram to --reply / the sender):
  {\"seq\", \"t\", \"status\", [\"reason\", \"detail\",] \"rate_limited\", \"length_m\": [..],
   \"tension_n\": [..], \"sag_correction_m\": [..], \"compute_us\"}

Safety policy:
  * Only feasible commands are sent: every command is the IK of a pose whose tensions are
    within the robot's bounds and whose cable models converged. An infeasible pose gives
    status \"infeasible\", an invalid message status \"error\", each with a reason, and
    the LAST FEASIBLE COMMAND (empty arrays before the first feasible pose).
  * Cable speed limit: no length changes by more than V * dt between commands (dt from the
    `t` stamps, at most the watchdog time). A faster target is replaced by the pose towards
    it that meets the limit (re-solved, so feasible); the answer has \"rate_limited\": true.
    If the lengths jump at a fixed pose (dsa switching LP vertices moves the sag), the
    limited command blends the last and the target command (both feasible).
    The first command is not limited: start the stream at the robot's current pose.
  * Watchdog: no input for T ms gives a {\"status\": \"hold\", \"seq\": null} answer with
    the last command, repeated every T ms of silence.
  * Bad messages (malformed JSON, missing or duplicate fields, wrong lengths, overflowing
    or huge numbers outside the pose limits, non-increasing `t`, a forward jump of `t` over
    60 s) get an error answer and the stream goes on; they do not move the stream's clock.
    Blank stdin lines are skipped.
  * compute_us: parse + controller step, excluding output and I/O.";

/// Arguments of `cdpr stream`.
#[derive(Debug, Args)]
#[command(after_long_help = POLICY)]
pub struct StreamArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    /// Read messages from standard input, one JSON object per line (the default).
    #[arg(long, conflicts_with = "listen")]
    pub stdin: bool,
    /// Receive datagrams on udp://HOST:PORT (port 0 picks a free port; the bound address is
    /// printed on stderr as `listening on udp://HOST:PORT`).
    #[arg(long, value_name = "udp://HOST:PORT")]
    pub listen: Option<String>,
    /// Send answers to udp://HOST:PORT instead of back to each datagram's sender.
    #[arg(long, value_name = "udp://HOST:PORT", requires = "listen")]
    pub reply: Option<String>,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Cable model: straight | elastic | catenary | elastic-catenary (surrogates
    /// icspa:FILE | cspa:FILE are recognised; they need the surrogate models).
    #[arg(long, default_value = "catenary")]
    pub cable: String,
    /// Sag IK: decoupled | coupled.
    #[arg(long, default_value = "decoupled")]
    pub coupling: String,
    /// Largest cable speed, m/s (commanded length change per second).
    #[arg(long, default_value_t = StreamSettings::default().max_cable_speed_m_s)]
    pub max_cable_speed_m_s: f64,
    /// Watchdog: a hold answer after this much silence, ms.
    #[arg(long, default_value_t = 200)]
    pub watchdog_ms: u64,
    /// Stop after this many input messages (bounded runs for tests and scripts).
    #[arg(long)]
    pub max_messages: Option<u64>,
}

/// The `--cable` choice: a physical model solved by the IK pipeline, or a surrogate file.
#[derive(Debug, Clone, PartialEq)]
pub enum StreamCable {
    /// straight | elastic | catenary | elastic-catenary.
    Physical(CableModel),
    /// `icspa:FILE`: the robot-independent ICSPA surrogate.
    Icspa(String),
    /// `cspa:FILE`: the per-robot CSPA surrogate.
    Cspa(String),
}

/// Parses `--cable` for the stream.
pub fn parse_stream_cable(s: &str) -> Result<StreamCable, CliError> {
    if let Some(f) = s.strip_prefix("icspa:") {
        Ok(StreamCable::Icspa(f.to_string()))
    } else if let Some(f) = s.strip_prefix("cspa:") {
        Ok(StreamCable::Cspa(f.to_string()))
    } else {
        parse_cable(s).map(StreamCable::Physical)
    }
}

/// The pipeline settings for the `--cable` choice.
fn pipeline_settings(a: &StreamArgs, robot: &cdpr::Robot) -> Result<PipelineSettings, CliError> {
    let tension = a.tension.settings(robot.cable_count())?;
    let (model, surrogate) = match parse_stream_cable(&a.cable)? {
        StreamCable::Physical(m) => (m, None),
        StreamCable::Icspa(_) | StreamCable::Cspa(_) => {
            // The same checks as `cdpr ik --cable icspa:FILE|cspa:FILE`; the surrogate
            // replaces the per-cable TRDA solve of the decoupled inextensible catenary.
            (
                CableModel::Catenary,
                super::ik::parse_surrogate(&a.cable, robot, &tension)?,
            )
        }
    };
    let coupling = parse_coupling(&a.coupling)?;
    if surrogate.is_some() && coupling == cdpr::sag::Coupling::Coupled {
        return Err(usage(
            "--coupling coupled needs a physical cable model (a surrogate predicts sag only)",
        ));
    }
    let settings = PipelineSettings {
        tension,
        cable: model,
        coupling,
        coupled: CoupledSettings::default(),
        load: a.tension.load()?,
        warm_start: true,
        surrogate: surrogate.map(|s| s as std::sync::Arc<dyn SagModel>),
    };
    Ok(settings)
}

fn udp_addr(s: &str, flag: &str) -> Result<SocketAddr, CliError> {
    let rest = s
        .strip_prefix("udp://")
        .ok_or_else(|| usage(format!("{flag}: expected udp://HOST:PORT, got `{s}`")))?;
    rest.to_socket_addrs()
        .map_err(|e| usage(format!("{flag}: `{s}`: {e}")))?
        .next()
        .ok_or_else(|| usage(format!("{flag}: `{s}` resolves to no address")))
}

/// The loop state shared by both transports.
struct Session {
    ctl: StreamController,
    answer: StreamAnswer,
    out: String,
    stats: Stats,
    watchdog: Duration,
}

impl Session {
    /// Parses and answers one message into `self.out` (JSON, no newline).
    fn message(&mut self, bytes: &[u8], started: Instant) {
        match json::parse(bytes) {
            Ok(m) => self.ctl.step(&m, &mut self.answer),
            Err(f) => self.ctl.reject(f.seq, f.t, f.error, &mut self.answer),
        }
        self.finish(started);
    }

    fn too_long(&mut self, started: Instant) {
        let e = MessageError::TooLong { limit: MAX_MESSAGE };
        self.ctl.reject(None, None, e, &mut self.answer);
        self.finish(started);
    }

    fn finish(&mut self, started: Instant) {
        let us = started.elapsed().as_secs_f64() * 1e6;
        self.answer.compute_us = us;
        self.stats.record(self.answer.status, us);
        self.out.clear();
        json::write_answer(&mut self.out, &self.answer);
    }

    fn hold(&mut self, silence: Duration) {
        self.ctl.hold(silence.as_secs_f64(), &mut self.answer);
        self.stats.record(StreamStatus::Hold, f64::NAN);
        self.out.clear();
        json::write_answer(&mut self.out, &self.answer);
    }
}

/// Counts per status and a 0.1 µs histogram of compute times (allocated once).
struct Stats {
    counts: [u64; 4],
    histogram: Vec<u32>,
    max_us: f64,
}

impl Stats {
    const BIN_US: f64 = 0.1;

    fn new() -> Stats {
        Stats {
            counts: [0; 4],
            histogram: vec![0; 100_000],
            max_us: 0.0,
        }
    }

    fn record(&mut self, status: StreamStatus, us: f64) {
        self.counts[status as usize] += 1;
        if us.is_finite() {
            let bin = ((us / Self::BIN_US) as usize).min(self.histogram.len() - 1);
            self.histogram[bin] += 1;
            self.max_us = self.max_us.max(us);
        }
    }

    fn quantile(&self, q: f64) -> f64 {
        let total: u64 = self.histogram.iter().map(|&c| u64::from(c)).sum();
        let want = (q * total as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        for (i, &c) in self.histogram.iter().enumerate() {
            seen += u64::from(c);
            if seen >= want {
                return (i as f64 + 1.0) * Self::BIN_US;
            }
        }
        f64::NAN
    }

    fn summary(&self) -> String {
        let [ok, infeasible, error, hold] = self.counts;
        format!(
            "cdpr stream: {} answers (ok {ok}, infeasible {infeasible}, error {error}, hold {hold}); \
             compute_us p50 {:.1} p99 {:.1} max {:.1}",
            ok + infeasible + error + hold,
            self.quantile(0.5),
            self.quantile(0.99),
            self.max_us
        )
    }
}

/// Runs the stream until end of input (stdin), `--max-messages`, or forever (UDP).
pub fn run(a: &StreamArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let settings = StreamSettings {
        max_cable_speed_m_s: a.max_cable_speed_m_s,
        watchdog_s: a.watchdog_ms as f64 * 1e-3,
        ..Default::default()
    };
    if let Some(field) = settings.invalid_field() {
        let flag = match field {
            "max_cable_speed_m_s" => "--max-cable-speed-m-s",
            "watchdog_s" => "--watchdog-ms",
            other => other,
        };
        return Err(usage(format!("{flag}: must be a positive number")));
    }
    let pipeline = pipeline_settings(a, &robot)?;
    let m = robot.cable_count();
    let mut session = Session {
        ctl: StreamController::new(&robot, pipeline, settings),
        answer: StreamAnswer::with_capacity(m),
        out: String::with_capacity(256 + 96 * m),
        stats: Stats::new(),
        watchdog: Duration::from_millis(a.watchdog_ms),
    };
    let what = format!(
        "{} with {} + {} cables, max cable speed {} m/s, watchdog {} ms",
        robot.name(),
        a.tension.tension.name(),
        a.cable,
        a.max_cable_speed_m_s,
        a.watchdog_ms
    );
    let result = match &a.listen {
        Some(listen) => {
            let reply = a
                .reply
                .as_deref()
                .map(|r| udp_addr(r, "--reply"))
                .transpose()?;
            run_udp(
                &mut session,
                udp_addr(listen, "--listen")?,
                reply,
                a.max_messages,
                &what,
            )
        }
        None => {
            eprintln!("cdpr stream: {what}, reading stdin");
            run_stdin(&mut session, a.max_messages)
        }
    };
    eprintln!("{}", session.stats.summary());
    result
}

/// What the stdin reader thread sends.
enum Input {
    /// One line without its newline.
    Line(Vec<u8>),
    /// A line longer than [`MAX_MESSAGE`] (discarded).
    TooLong(Vec<u8>),
    /// End of input or a read error.
    End(Option<std::io::Error>),
}

/// Reads lines into recycled buffers (`spare`) and sends them; stops at end of input or
/// when the main loop hangs up.
fn read_lines(tx: SyncSender<Input>, spare: Receiver<Vec<u8>>) {
    let mut stdin = std::io::stdin().lock();
    loop {
        let mut buf = spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(1024));
        buf.clear();
        let got = (&mut stdin)
            .take(MAX_MESSAGE as u64 + 1)
            .read_until(b'\n', &mut buf);
        let input = match got {
            Err(e) => Input::End(Some(e)),
            Ok(0) => Input::End(None),
            Ok(_) if buf.last() == Some(&b'\n') => {
                buf.pop();
                if buf.last() == Some(&b'\r') {
                    buf.pop();
                }
                Input::Line(buf)
            }
            Ok(n) if n > MAX_MESSAGE => {
                // Discard the rest of the line.
                let mut sink = Vec::with_capacity(4096);
                loop {
                    sink.clear();
                    match (&mut stdin).take(4096).read_until(b'\n', &mut sink) {
                        Ok(0) | Err(_) => break,
                        Ok(_) if sink.last() == Some(&b'\n') => break,
                        Ok(_) => {}
                    }
                }
                Input::TooLong(buf)
            }
            Ok(_) => Input::Line(buf), // last line without a newline
        };
        let end = matches!(input, Input::End(_));
        if tx.send(input).is_err() || end {
            return;
        }
    }
}

fn run_stdin(s: &mut Session, max_messages: Option<u64>) -> Result<(), CliError> {
    let (tx, rx) = sync_channel::<Input>(64);
    let (spare_tx, spare_rx) = sync_channel::<Vec<u8>>(66);
    std::thread::spawn(move || read_lines(tx, spare_rx));
    let mut stdout = std::io::stdout().lock();
    let mut last_input = Instant::now();
    let mut count = 0u64;
    loop {
        if max_messages.is_some_and(|n| count >= n) {
            break;
        }
        let buf = match rx.recv_timeout(s.watchdog) {
            Ok(Input::Line(buf)) => {
                let started = Instant::now();
                last_input = started;
                if buf.iter().all(u8::is_ascii_whitespace) {
                    let _ = spare_tx.try_send(buf);
                    continue;
                }
                s.message(&buf, started);
                buf
            }
            Ok(Input::TooLong(buf)) => {
                let started = Instant::now();
                last_input = started;
                s.too_long(started);
                buf
            }
            Ok(Input::End(None)) | Err(RecvTimeoutError::Disconnected) => break,
            Ok(Input::End(Some(e))) => {
                return Err(CliError::Internal(format!("reading stdin: {e}")))
            }
            Err(RecvTimeoutError::Timeout) => {
                s.hold(last_input.elapsed());
                s.out.push('\n');
                stdout.write_all(s.out.as_bytes())?;
                stdout.flush()?;
                continue;
            }
        };
        count += 1;
        s.out.push('\n');
        stdout.write_all(s.out.as_bytes())?;
        stdout.flush()?;
        let _ = spare_tx.try_send(buf);
    }
    Ok(())
}

fn run_udp(
    s: &mut Session,
    listen: SocketAddr,
    reply: Option<SocketAddr>,
    max_messages: Option<u64>,
    what: &str,
) -> Result<(), CliError> {
    let socket = UdpSocket::bind(listen)
        .map_err(|e| usage(format!("--listen: cannot bind {listen}: {e}")))?;
    socket
        .set_read_timeout(Some(s.watchdog))
        .map_err(|e| CliError::Internal(format!("socket timeout: {e}")))?;
    let bound = socket
        .local_addr()
        .map_err(|e| CliError::Internal(format!("socket address: {e}")))?;
    eprintln!("cdpr stream: {what}, listening on udp://{bound}");
    let mut buf = vec![0u8; MAX_MESSAGE + 1];
    let mut last_sender: Option<SocketAddr> = None;
    let mut last_input = Instant::now();
    let mut count = 0u64;
    while max_messages.is_none_or(|n| count < n) {
        let dest = match socket.recv_from(&mut buf) {
            Ok((n, from)) => {
                let started = Instant::now();
                last_input = started;
                last_sender = Some(from);
                count += 1;
                if n > MAX_MESSAGE {
                    s.too_long(started);
                } else {
                    s.message(&buf[..n], started);
                }
                reply.unwrap_or(from)
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                match reply.or(last_sender) {
                    Some(d) => {
                        s.hold(last_input.elapsed());
                        d
                    }
                    None => continue,
                }
            }
            // An ICMP "port unreachable" for an earlier answer: the peer went away.
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::ConnectionRefused | std::io::ErrorKind::ConnectionReset
                ) =>
            {
                continue
            }
            Err(e) => return Err(CliError::Internal(format!("receiving: {e}"))),
        };
        // A lost answer is the client's problem to notice (seq); never stop the loop.
        let _ = socket.send_to(s.out.as_bytes(), dest);
    }
    Ok(())
}
