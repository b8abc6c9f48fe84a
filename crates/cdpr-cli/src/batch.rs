//! Streams rows through a per-thread solver in parallel chunks, writing results in input
//! order: constant memory, both cores, order preserved.
//!
//! The chunks are pipelined: while the worker threads solve chunk `k`, one task writes the
//! output of chunk `k − 1` and parses chunk `k + 1` (and then joins the solving), so reading
//! and writing do not leave a core idle. Every row is solved from a cold start by whichever
//! thread gets it, so the output does not depend on the thread count.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::error::CliError;
use crate::input::Row;

/// Rows per parallel chunk: large enough to amortise scheduling, small enough to keep memory
/// flat (a chunk of results is a few MB at most; two chunks are in flight).
const CHUNK: usize = 2048;

/// Rows per block of [`run_blocks`]: one task solves a block in order and renders it into one
/// buffer (one allocation per block instead of one per row).
const BLOCK: usize = 32;

fn next_chunk(rows: &mut (impl Iterator<Item = Row> + Send)) -> Vec<Row> {
    let mut chunk = Vec::with_capacity(CHUNK);
    chunk.extend(rows.by_ref().take(CHUNK));
    chunk
}

/// The pipeline: `process(chunk, offset)` in parallel with `sink(previous result)` and the
/// parsing of the next chunk.
fn drive<B, P, W>(
    mut rows: impl Iterator<Item = Row> + Send,
    process: P,
    mut sink: W,
) -> Result<(), CliError>
where
    B: Send,
    P: Fn(&[Row], usize) -> B + Sync,
    W: FnMut(B) -> Result<(), CliError> + Send,
{
    let mut cur = next_chunk(&mut rows);
    let mut pending: Option<B> = None;
    let mut offset = 0;
    while !cur.is_empty() {
        let (done, (next, written)) = rayon::join(
            || process(&cur, offset),
            || {
                let written = pending.take().map_or(Ok(()), &mut sink);
                // Stop reading once the output is gone (e.g. a closed pipe).
                let next = if written.is_ok() {
                    next_chunk(&mut rows)
                } else {
                    Vec::new()
                };
                (next, written)
            },
        );
        written?;
        offset += cur.len();
        pending = Some(done);
        cur = next;
    }
    match pending {
        Some(p) => sink(p),
        None => Ok(()),
    }
}

/// Runs `solve` on every row (per-thread state from `init`; the second argument is the row's
/// 0-based index) and hands results to `sink` in order.
pub fn run<S, T, I, F, W>(
    rows: impl Iterator<Item = Row> + Send,
    init: I,
    solve: F,
    mut sink: W,
) -> Result<(), CliError>
where
    T: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &Row, usize) -> T + Sync + Send,
    W: FnMut(T) -> Result<(), CliError> + Send,
{
    drive(
        rows,
        |chunk, offset| {
            chunk
                .par_iter()
                .enumerate()
                .map_init(&init, |s, (i, r)| solve(s, r, offset + i))
                .collect::<Vec<T>>()
        },
        |results| results.into_iter().try_for_each(&mut sink),
    )
}

/// Like [`run`], but `solve` appends each row's output text to a buffer shared by a block of
/// consecutive rows, and `sink` gets each block's text and its row count, in order. The block
/// buffers are recycled once written (no fresh pages to fault in per block).
pub fn run_blocks<S, I, F, W>(
    rows: impl Iterator<Item = Row> + Send,
    init: I,
    solve: F,
    mut sink: W,
) -> Result<(), CliError>
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &Row, usize, &mut Vec<u8>) -> Result<(), CliError> + Sync + Send,
    W: FnMut(&[u8], usize) -> Result<(), CliError> + Send,
{
    let pool = Mutex::new(Vec::<Vec<u8>>::new());
    let take = || {
        pool.lock()
            .ok()
            .and_then(|mut p| p.pop())
            .unwrap_or_default()
    };
    drive(
        rows,
        |chunk, offset| {
            chunk
                .par_chunks(BLOCK)
                .enumerate()
                .map_init(&init, |s, (b, block)| {
                    let mut buf = take();
                    for (k, r) in block.iter().enumerate() {
                        solve(s, r, offset + b * BLOCK + k, &mut buf)?;
                    }
                    Ok((buf, block.len()))
                })
                .collect::<Vec<Result<(Vec<u8>, usize), CliError>>>()
        },
        |blocks| {
            for b in blocks {
                let (mut text, count) = b?;
                sink(&text, count)?;
                text.clear();
                if let Ok(mut p) = pool.lock() {
                    p.push(text);
                }
            }
            Ok(())
        },
    )
}
