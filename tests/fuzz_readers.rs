//! Property tests of every input reader: generated inputs, mutated from the
//! real sample files, never make a reader panic; an accepted input gives
//! values that satisfy the reader's documented invariants; a refused input
//! gives an error that names the file it was given.
//!
//! Readers: photos (`io::read_photo`), contour CSV, `friction.csv`,
//! `wear.csv`, `mass.csv`, the stress-stretch CSV of `fit yeoh`, the master
//! curve CSV of `fit prony`, `campaign.toml`, `material.toml`, `test.toml`,
//! the stage parameter file (`--params`), the wear-law file (`wear --wear`)
//! and the Abaqus `.inp` reader (plane and hexahedral).
//!
//! The generator is deterministic: case `i` of reader `r` draws from
//! `Rng::derive(SEED ^ hash(r), i)`, so a failure message names the reader,
//! the seed and the case, and the same case comes back on every run.
//!
//! * default run: [`QUICK`] inputs per reader;
//! * `cargo test --release --test fuzz_readers -- --ignored`: [`FULL`]
//!   inputs per reader, printing `fuzz READER: N inputs, K ok, M err, 0 panics`.

use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Once;
use treadwear::config::{
    read_wear_law, CampaignFile, FrictionTable, MassSeries, MaterialFile, StageParams, TestCase,
    WearBasis, WearLawTable, WearTable,
};
use treadwear::geometry::{segments_cross, Contour, MIN_CONTOUR_POINTS};
use treadwear::io::{
    parse_contour_csv, read_contour_csv, read_photo, write_contour_csv, CsvTable, MAX_PHOTO_PIXELS,
};
use treadwear::mesh::{extrude, read_inp, read_inp_hex, write_inp, write_inp_hex, QuadMesh};
use treadwear::rng::Rng;

/// Base seed of the generator.
const SEED: u64 = 0x7EAD_F022_2026_0014;
/// Inputs per reader in the default test run.
const QUICK: usize = 300;
/// Inputs per reader in the ignored test.
const FULL: usize = 10_000;

const SAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/samples");

fn sample(rel: &str) -> Vec<u8> {
    let p = Path::new(SAMPLES).join(rel);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

// ---------------------------------------------------------------------------
// Panics: recorded per thread instead of printed, so that the harness can
// report them with the seed and case.

thread_local! {
    static LAST_PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let in_reader = LAST_PANIC.with(|l| {
                if l.borrow().as_str() == "armed" {
                    *l.borrow_mut() = info.to_string();
                    true
                } else {
                    false
                }
            });
            if !in_reader {
                default(info);
            }
        }));
    });
}

// ---------------------------------------------------------------------------
// The mutator.

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Csv,
    Toml,
    Inp,
    Image,
}

/// Cells that readers of numbers meet in files written by people and programs.
const NUMBERS: &[&str] = &[
    "NaN",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "-Infinity",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "1e308",
    "-1e308",
    "1e309",
    "-1e309",
    "4.9e-324",
    "1e-320",
    "-1",
    "-1e-9",
    "1",
    "2",
    "3",
    "0.5",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "0x10",
    "1_000",
    "1,5",
    "",
    " ",
    "\"\"",
    "\"1.0\"",
    "1e",
    "e5",
    ".",
    "-",
    "+",
    "1.2.3",
    "\u{0661}",
    "\u{FF11}",
    "1\u{00A0}",
];

/// TOML values of other types and edge values.
const TOML_VALUES: &[&str] = &[
    "\"text\"",
    "\"\"",
    "''",
    "[1, 2]",
    "[]",
    "[[1]]",
    "[\"a\", \"b\"]",
    "[nan, inf]",
    "[-1.0, 5.0]",
    "[1.0, 2.0, 3.0]",
    "[0.5, 0.6]",
    "[1e308, 1e308]",
    "{ a = 1 }",
    "{}",
    "true",
    "false",
    "1979-05-27T07:32:00Z",
    "07:32:00",
    "nan",
    "+nan",
    "-inf",
    "+inf",
    "1e400",
    "1.0e-400",
    "-0.0",
    "0",
    "-1",
    "1",
    "0.49",
    "0.5",
    "-1.0",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "0x7fffffffffffffff",
    "0o777",
    "0b101",
    "1_000",
    "'''\nmulti'''",
    "\"\\u00e9\"",
    "\"\\uD800\"",
    "\"unterminated",
    "[1, ",
    "",
];

/// Whole TOML lines: tables and keys of the formats, repeated or misplaced.
const TOML_LINES: &[&str] = &[
    "[block]",
    "[rig]",
    "[material]",
    "[yeoh]",
    "[maxwell]",
    "[photo]",
    "[mesh]",
    "[solver]",
    "[wear]",
    "[[yeoh]]",
    "[[block]]",
    "[material.yeoh]",
    "[material.maxwell]",
    "[a.b.c]",
    "[]",
    "[",
    "unknown = 1",
    "file = \"material.toml\"",
    "file = \"\"",
    "file = 1",
    "c10 = 0.5",
    "c10 = 0",
    "c20 = 1e308",
    "poisson = 0.5",
    "poisson = -1",
    "length_mm = 1e308",
    "width_mm = -0.0",
    "density_g_per_mm3 = -1",
    "aluminium_track_mm = nan",
    "nx = 18446744073709551615",
    "ny = 0",
    "runs = 4294967296",
    "runs = 0",
    "pressure_mpa = inf",
    "velocity_mm_s = 0",
    "top_y_px = [nan, 1.0]",
    "top_y_px = [-10.0, 5.0]",
    "seed_px = [1e308, -5.0]",
    "seed_px = [1.0]",
    "block_length_mm = 1e-320",
    "gamma = [0.5, 0.6]",
    "gamma = []",
    "tau_s = [1.0, 2.0]",
    "tau_s = [1e308, 0]",
    "material = 5",
    "friction = \"tanh:nan\"",
    "friction = \"bilinear:\"",
    "friction = \"bilinear:1e-320\"",
    "friction = \":\"",
    "method = \"other\"",
    "basis = \"area\"",
    "k_w = 0",
    "a_w = 1e308",
    "max_increment = 2",
    "min_increment = 0",
    "contour_level = 3.4e38",
    "gaussian_sigma = 1e39",
    "blue_min = -0.0",
    "= 1",
    "a.b = 1",
    "\"quoted key\" = 1",
    "key = 1 # comment",
    "# comment",
    "",
];

/// `.inp` lines: keywords and data the reader meets, with edge values.
const INP_LINES: &[&str] = &[
    "*NODE",
    "*NODE, NSET=NALL",
    "*node",
    "*ELEMENT, TYPE=CPE4, ELSET=BLOCK",
    "*ELEMENT, TYPE=C3D8, ELSET=BLOCK",
    "*ELEMENT, TYPE=CPS4",
    "*ELEMENT",
    "*ELEMENT, TYPE=",
    "*ELEMENT, TYPE=S4R",
    "*NSET, NSET=TOP, GENERATE",
    "*NSET, NSET=TOP",
    "*NSET, NSET=",
    "*NSET",
    "*ELSET, ELSET=ALL, GENERATE",
    "*ELSET, ELSET=ALL",
    "*SURFACE, NAME=S_TOP, TYPE=ELEMENT",
    "*INCLUDE, INPUT=other.inp",
    "*",
    "*,",
    "**",
    "** grid: nx = 18446744073709551615, ny = 18446744073709551615",
    "** grid: nx = 4294967296, ny = 4294967297, nz = 3",
    "** grid: nx = 9223372036854775807, ny = 1",
    "** grid: nx = 3, ny = 3, nz = 18446744073709551615",
    "** grid: nx = 0, ny = 1",
    "** grid: nx = 8, ny = 3",
    "** grid: ny = 3",
    "** grid:",
    "** grid: nx",
    "1, 18446744073709551615, 1",
    "1, 18446744073709551615",
    "1, 4000000000, 1",
    "1, 100000000, 1",
    "2, 1",
    "1, 5, 0",
    "18446744073709551615, 0, 0",
    "0, 0, 0",
    "1, 0, 0, 0, 0",
    "1, nan, 0",
    "1, 1e309, 0",
    "1, 1, 2, 3",
    "1, 1, 2, 3, 4, 5, 6, 7, 8, 9",
    "1,",
    ",",
    ", , ,",
    "ALL",
    "TOP, BOTTOM",
    "BLOCK",
    "1e5, 0, 0",
    "-1, 0, 0",
];

/// CSV lines: headers, rows of the wrong width, edge values.
const CSV_LINES: &[&str] = &[
    "x_mm,y_mm",
    "pressure_mpa,velocity_mm_s,mu",
    "pressure_mpa,velocity_mm_s,sliding_distance_mm,mass_loss_mg",
    "run,sliding_distance_mm,mass_loss_mg",
    "mode,stretch,nominal_stress_mpa",
    "frequency_hz,storage_mpa,loss_mpa",
    "uniaxial,1.5,0.4",
    "torsion,1.5,0.4",
    "1,2",
    "1,2,3",
    "1,2,3,4,5,6,7,8",
    ",,,",
    ",",
    "#",
    "# comment,with,commas",
    "   ",
    "\t",
    "0,0",
    "0,0,0",
    "1e308,1e308,1e308",
    "nan,nan,nan",
    "-0,-0,-0",
    "1,200,3.3",
    "0.4,10,1.2",
    "0.4,10,4000,42.56",
    "\"1\",\"2\"",
];

fn pick<'a, T>(rng: &mut Rng, v: &'a [T]) -> &'a T {
    &v[rng.below(v.len())]
}

/// Byte ranges of the lines of `b` (without the `\n`).
fn line_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((start, i));
            start = i + 1;
        }
    }
    if start < b.len() {
        out.push((start, b.len()));
    }
    out
}

/// Byte ranges of the number-like tokens of `b`.
fn number_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let numeric = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'+' | b'-');
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if numeric(b[i]) && (i == 0 || !b[i - 1].is_ascii_alphabetic() && b[i - 1] != b'_') {
            let s = i;
            while i < b.len() && numeric(b[i]) {
                i += 1;
            }
            if b[s..i].iter().any(|c| c.is_ascii_digit())
                && (i == b.len() || !b[i].is_ascii_alphabetic() && b[i] != b'_')
            {
                out.push((s, i));
            }
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the fields of `b`: between `,`, `=`, `[`, `]`, `\n`.
fn field_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if matches!(c, b',' | b'=' | b'[' | b']' | b'\n') {
            out.push((start, i));
            start = i + 1;
        }
    }
    out.push((start, b.len()));
    out
}

fn splice(b: &[u8], (s, e): (usize, usize), with: &[u8]) -> Vec<u8> {
    let mut v = Vec::with_capacity(b.len() + with.len());
    v.extend_from_slice(&b[..s]);
    v.extend_from_slice(with);
    v.extend_from_slice(&b[e..]);
    v
}

fn join_lines(lines: &[Vec<u8>], trailing: bool) -> Vec<u8> {
    let mut v = lines.join(&b'\n');
    if trailing {
        v.push(b'\n');
    }
    v
}

fn lines_of(b: &[u8]) -> (Vec<Vec<u8>>, bool) {
    let trailing = b.last() == Some(&b'\n');
    let lines = line_spans(b)
        .iter()
        .map(|&(s, e)| b[s..e].to_vec())
        .collect();
    (lines, trailing)
}

/// Column `k` of every line that has it removed (`dup`: duplicated).
fn edit_column(b: &[u8], k: usize, dup: bool) -> Vec<u8> {
    let (lines, trailing) = lines_of(b);
    let lines: Vec<Vec<u8>> = lines
        .into_iter()
        .map(|l| {
            let mut cells: Vec<&[u8]> = l.split(|&c| c == b',').collect();
            if k < cells.len() {
                if dup {
                    cells.insert(k, cells[k]);
                } else {
                    cells.remove(k);
                }
            }
            cells.join(&b","[..])
        })
        .collect();
    join_lines(&lines, trailing)
}

/// One mutation of a text input; returns the new bytes and what was done.
fn mutate_text(rng: &mut Rng, b: &[u8], kind: Kind) -> (Vec<u8>, String) {
    let n = b.len();
    let pos = |rng: &mut Rng| if n == 0 { 0 } else { rng.below(n + 1) };
    match rng.below(20) {
        0 => {
            if n == 0 {
                return (b.to_vec(), "none".into());
            }
            let i = rng.below(n);
            let bit = rng.below(8);
            let mut v = b.to_vec();
            v[i] ^= 1 << bit;
            (v, format!("flip bit {bit} of byte {i}"))
        }
        1 => {
            if n == 0 {
                return (vec![0xff], "byte 0xff".into());
            }
            let i = rng.below(n);
            let c = (rng.next_u64() & 0xff) as u8;
            let mut v = b.to_vec();
            v[i] = c;
            (v, format!("byte {i} = {c:#04x}"))
        }
        2 => {
            let i = pos(rng);
            (b[..i].to_vec(), format!("truncate at byte {i}"))
        }
        3 => {
            // truncate just after a character of a given kind
            let classes: &[&[u8]] = &[
                b"\n",
                b",",
                b"=",
                b"[",
                b".",
                b"e",
                b"\"",
                b"*",
                b"0123456789",
            ];
            let class = pick(rng, classes);
            let at: Vec<usize> = (0..n).filter(|&i| class.contains(&b[i])).collect();
            if at.is_empty() {
                return (b.to_vec(), "none".into());
            }
            let i = *pick(rng, &at) + rng.below(2);
            let i = i.min(n);
            (
                b[..i].to_vec(),
                format!(
                    "truncate at byte {i} (after {:?})",
                    String::from_utf8_lossy(class)
                ),
            )
        }
        4 => {
            let (mut lines, t) = lines_of(b);
            if lines.is_empty() {
                return (b.to_vec(), "none".into());
            }
            let k = rng.below(lines.len());
            lines.remove(k);
            (join_lines(&lines, t), format!("delete line {}", k + 1))
        }
        5 => {
            let (mut lines, t) = lines_of(b);
            if lines.is_empty() {
                return (b.to_vec(), "none".into());
            }
            let k = rng.below(lines.len());
            let to = rng.below(lines.len() + 1);
            let l = lines[k].clone();
            lines.insert(to, l);
            (
                join_lines(&lines, t),
                format!("duplicate line {} before line {}", k + 1, to + 1),
            )
        }
        6 => {
            let (mut lines, t) = lines_of(b);
            if lines.len() < 2 {
                return (b.to_vec(), "none".into());
            }
            let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
            lines.swap(i, j);
            (
                join_lines(&lines, t),
                format!("swap lines {} and {}", i + 1, j + 1),
            )
        }
        7 => {
            let k = rng.below(9);
            (edit_column(b, k, false), format!("delete column {}", k + 1))
        }
        8 => {
            let k = rng.below(9);
            (
                edit_column(b, k, true),
                format!("duplicate column {}", k + 1),
            )
        }
        9 | 10 => {
            let spans = number_spans(b);
            if spans.is_empty() {
                return (b.to_vec(), "none".into());
            }
            let s = *pick(rng, &spans);
            let with = if kind == Kind::Toml && rng.below(2) == 0 {
                pick(rng, TOML_VALUES)
            } else {
                pick(rng, NUMBERS)
            };
            (
                splice(b, s, with.as_bytes()),
                format!("number at byte {} = {with:?}", s.0),
            )
        }
        11 => {
            let spans = field_spans(b);
            let s = *pick(rng, &spans);
            let (with, what) = match rng.below(4) {
                0 => (Vec::new(), "empty".to_string()),
                1 => (vec![b'9'; 100_000], "100000 digits".to_string()),
                2 => (vec![b'x'; 100_000], "100000 letters".to_string()),
                _ => {
                    let mut v = b"1".to_vec();
                    v.extend(std::iter::repeat_n(b'0', 400));
                    (v, "1e400 written out".to_string())
                }
            };
            (
                splice(b, s, &with),
                format!("field at byte {} = {what}", s.0),
            )
        }
        12 => {
            let mut v = "\u{feff}".as_bytes().to_vec();
            v.extend_from_slice(b);
            (v, "byte-order mark".into())
        }
        13 => {
            let mut v = Vec::with_capacity(n + n / 10);
            for &c in b {
                if c == b'\n' {
                    v.push(b'\r');
                }
                v.push(c);
            }
            (v, "CRLF line ends".into())
        }
        14 => {
            let bad: &[&[u8]] = &[
                b"\xff",
                b"\xfe\xff",
                b"\xc3",
                b"\xed\xa0\x80",
                b"\xf4\x90\x80\x80",
                b"\x00",
                b"\r",
                b"\x1b[31m",
                b"\xc0\xaf",
            ];
            let with = pick(rng, bad);
            let i = pos(rng);
            (
                splice(b, (i, i), with),
                format!("insert {with:?} at byte {i}"),
            )
        }
        15 | 16 => {
            let table = match kind {
                Kind::Toml => TOML_LINES,
                Kind::Inp => INP_LINES,
                _ => CSV_LINES,
            };
            let line = pick(rng, table);
            let (mut lines, t) = lines_of(b);
            let at = rng.below(lines.len() + 1);
            lines.insert(at, line.as_bytes().to_vec());
            (
                join_lines(&lines, t),
                format!("insert line {line:?} at line {}", at + 1),
            )
        }
        17 => {
            let (mut lines, t) = lines_of(b);
            if lines.is_empty() {
                return (b.to_vec(), "none".into());
            }
            let k = rng.below(lines.len());
            let times = 1 + rng.below(3000);
            let l = lines[k].clone();
            for _ in 0..times {
                lines.insert(k, l.clone());
            }
            (
                join_lines(&lines, t),
                format!("repeat line {} {times} times", k + 1),
            )
        }
        18 => {
            // a value of another type after `=` (TOML) or another cell (CSV, .inp)
            let eqs: Vec<usize> = (0..n).filter(|&i| b[i] == b'=' || b[i] == b',').collect();
            if eqs.is_empty() {
                return (b.to_vec(), "none".into());
            }
            let i = *pick(rng, &eqs) + 1;
            let end = (i..n)
                .find(|&j| b[j] == b'\n' || (b[i - 1] == b',' && b[j] == b','))
                .unwrap_or(n);
            let with = if kind == Kind::Toml {
                pick(rng, TOML_VALUES)
            } else {
                pick(rng, NUMBERS)
            };
            (
                splice(b, (i, end), format!(" {with}").as_bytes()),
                format!("value at byte {i} = {with:?}"),
            )
        }
        _ => {
            if rng.below(4) == 0 {
                (Vec::new(), "empty file".into())
            } else {
                // random printable garbage at a random place
                let len = 1 + rng.below(40);
                let g: Vec<u8> = (0..len)
                    .map(|_| b" ,=[]\"'#*.-+e0123456789abcxyz\n\t"[rng.below(31)])
                    .collect();
                let i = pos(rng);
                (
                    splice(b, (i, i), &g),
                    format!("insert {:?} at byte {i}", String::from_utf8_lossy(&g)),
                )
            }
        }
    }
}

// ----- images

const CRC_POLY: u32 = 0xEDB8_8320;

fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                CRC_POLY ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// PNG chunks: (start of the length field, data length).
fn png_chunks(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 8;
    while i + 12 <= b.len() {
        let len = u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]) as usize;
        if i + 12 + len > b.len() {
            break;
        }
        out.push((i, len));
        i += 12 + len;
    }
    out
}

/// Recompute every PNG chunk CRC (so that the decoder goes past the CRC check).
fn fix_png_crcs(b: &mut [u8]) {
    for (i, len) in png_chunks(b) {
        let crc = crc32(&b[i + 4..i + 8 + len]);
        b[i + 8 + len..i + 12 + len].copy_from_slice(&crc.to_be_bytes());
    }
}

/// A PNG whose header claims `w` x `h` pixels (CRC fixed).
fn png_with_size(b: &[u8], w: u32, h: u32) -> Vec<u8> {
    let mut v = b.to_vec();
    if v.len() >= 33 && &v[12..16] == b"IHDR" {
        v[16..20].copy_from_slice(&w.to_be_bytes());
        v[20..24].copy_from_slice(&h.to_be_bytes());
        fix_png_crcs(&mut v);
    }
    v
}

/// A JPEG whose frame header claims `w` x `h` pixels.
fn jpeg_with_size(b: &[u8], w: u16, h: u16) -> Vec<u8> {
    let mut v = b.to_vec();
    if let Some(i) =
        (0..v.len().saturating_sub(9)).find(|&i| v[i] == 0xFF && matches!(v[i + 1], 0xC0..=0xC2))
    {
        v[i + 5..i + 7].copy_from_slice(&h.to_be_bytes());
        v[i + 7..i + 9].copy_from_slice(&w.to_be_bytes());
    }
    v
}

const SIZES: &[u32] = &[
    0,
    1,
    2,
    3,
    7,
    65_535,
    65_536,
    100_000,
    1 << 20,
    0x7FFF_FFFF,
    0x8000_0000,
    u32::MAX,
];

fn mutate_image(rng: &mut Rng, b: &[u8]) -> (Vec<u8>, String) {
    let n = b.len();
    let png = b.starts_with(b"\x89PNG");
    match rng.below(12) {
        0 | 1 => {
            let mut v = b.to_vec();
            let flips = 1 + rng.below(8);
            for _ in 0..flips {
                let i = rng.below(n);
                v[i] ^= 1 << rng.below(8);
            }
            (v, format!("{flips} bit flips"))
        }
        2 => {
            let mut v = b.to_vec();
            let i = rng.below(n.min(128));
            v[i] = (rng.next_u64() & 0xff) as u8;
            (v, format!("header byte {i} changed"))
        }
        3 | 4 => {
            let i = rng.below(n);
            (b[..i].to_vec(), format!("truncate at byte {i} of {n}"))
        }
        5 => {
            let (w, h) = (*pick(rng, SIZES), *pick(rng, SIZES));
            if png {
                (
                    png_with_size(b, w, h),
                    format!("PNG header claims {w} x {h} px"),
                )
            } else {
                let (w, h) = (w.min(65_535) as u16, h.min(65_535) as u16);
                (
                    jpeg_with_size(b, w, h),
                    format!("JPEG header claims {w} x {h} px"),
                )
            }
        }
        6 if png && n > 33 => {
            // damage the pixel data but keep the CRCs right
            let mut v = b.to_vec();
            let flips = 1 + rng.below(16);
            for _ in 0..flips {
                let i = 33 + rng.below(n - 33);
                v[i] = (rng.next_u64() & 0xff) as u8;
            }
            fix_png_crcs(&mut v);
            (v, format!("{flips} bytes changed, CRCs fixed"))
        }
        7 if png && !png_chunks(b).is_empty() => {
            // drop or duplicate a chunk
            let chunks = png_chunks(b);
            let (i, len) = *pick(rng, &chunks);
            let chunk = b[i..i + 12 + len].to_vec();
            if rng.below(2) == 0 {
                (
                    splice(b, (i, i + 12 + len), &[]),
                    format!("drop chunk at byte {i}"),
                )
            } else {
                (
                    splice(b, (i, i), &chunk),
                    format!("duplicate chunk at byte {i}"),
                )
            }
        }
        8 => {
            let magic: &[&[u8]] = &[
                b"GIF89a\x01\x00\x01\x00",
                b"BM\x00\x00",
                b"II*\x00",
                b"RIFF\x00\x00\x00\x00WEBPVP8 ",
                b"\x00\x00\x01\x00",
                b"P6\n1 1\n255\n",
                b"\xff\xd8\xff",
                b"\x89PNG\r\n\x1a\n",
            ];
            let m = pick(rng, magic);
            let keep = rng.below(n.min(64));
            let mut v = m.to_vec();
            v.extend_from_slice(&b[keep..]);
            (v, format!("starts with {m:?}"))
        }
        9 => {
            let i = rng.below(n);
            let len = 1 + rng.below(4096);
            let g: Vec<u8> = (0..len).map(|_| (rng.next_u64() & 0xff) as u8).collect();
            (
                splice(b, (i, i), &g),
                format!("{len} random bytes at byte {i}"),
            )
        }
        10 => {
            let i = rng.below(n);
            let j = (i + 1 + rng.below(4096)).min(n);
            (splice(b, (i, j), &[]), format!("delete bytes {i}..{j}"))
        }
        _ => (Vec::new(), "empty file".into()),
    }
}

/// 1 to 3 mutations of `base`.
fn generate(rng: &mut Rng, base: &[u8], kind: Kind) -> (Vec<u8>, String) {
    let k = 1 + rng.below(3);
    let mut b = base.to_vec();
    let mut what = Vec::new();
    for _ in 0..k {
        let (v, w) = if kind == Kind::Image && !b.is_empty() {
            mutate_image(rng, &b)
        } else {
            mutate_text(rng, &b, kind)
        };
        b = v;
        what.push(w);
    }
    (b, what.join("; "))
}

// ---------------------------------------------------------------------------
// The harness.

/// What a reader made of an input: accepted (the invariants checked, an
/// `Err` naming the one that failed) or refused with a message.
type Outcome = Result<Result<(), String>, String>;

struct Reader {
    name: &'static str,
    kind: Kind,
    /// Valid inputs the generator starts from (each must be accepted).
    seeds: Vec<Vec<u8>>,
    /// Inputs that are always run (regressions and hand-made edge cases):
    /// (what, bytes, must the reader refuse it).
    fixed: Vec<(&'static str, Vec<u8>, bool)>,
    /// The file the input is written to, inside the reader's folder.
    file_name: &'static str,
    /// Does the reader get the folder (true) or the file (false)?
    takes_dir: bool,
    /// Does the reader always read the file (or only when the input is not
    /// UTF-8 text, which it otherwise parses in memory)?
    reads_file: bool,
    /// Other files of the folder (name, content).
    beside: Vec<(&'static str, Vec<u8>)>,
    run: fn(&[u8], &Path) -> Outcome,
}

#[derive(Default)]
struct Tally {
    inputs: usize,
    ok: usize,
    err: usize,
    failures: Vec<String>,
}

fn show(b: &[u8]) -> String {
    let s = String::from_utf8_lossy(&b[..b.len().min(400)]).into_owned();
    if b.len() > 400 {
        format!("{s:?} ... ({} bytes)", b.len())
    } else {
        format!("{s:?}")
    }
}

fn name_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, c| {
        (h ^ c as u64).wrapping_mul(0x100_0000_01b3)
    })
}

fn run_reader(r: &Reader, n: usize) -> Tally {
    quiet_panics();
    // a memory file system where there is one: 140 000 files are written
    let tmp = Path::new("/dev/shm");
    let tmp = if tmp.is_dir() {
        tmp.to_path_buf()
    } else {
        std::env::temp_dir()
    };
    let dir = tmp.join(format!(
        "treadwear-fuzz-{}-{n}-{}",
        std::process::id(),
        r.name.replace(['.', ' ', '/'], "-")
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, content) in &r.beside {
        std::fs::write(dir.join(name), content).unwrap();
    }
    let file = dir.join(r.file_name);
    let given: PathBuf = if r.takes_dir {
        dir.clone()
    } else {
        file.clone()
    };
    let given_text = given.display().to_string();
    let seed = SEED ^ name_hash(r.name);
    let mut t = Tally::default();
    let one = |what: String, input: &[u8], must_refuse: Option<bool>, t: &mut Tally| {
        // the text readers read a file only when the input is not UTF-8
        if r.reads_file || std::str::from_utf8(input).is_err() {
            std::fs::write(&file, input).unwrap();
        }
        LAST_PANIC.with(|l| *l.borrow_mut() = "armed".into());
        let out = catch_unwind(AssertUnwindSafe(|| (r.run)(input, &given)));
        let panic = LAST_PANIC.with(|l| std::mem::take(&mut *l.borrow_mut()));
        t.inputs += 1;
        let fail = |t: &mut Tally, why: String| {
            t.failures.push(format!(
                "fuzz {} (seed {seed:#x}) {what}: {why}\n  input: {}",
                r.name,
                show(input)
            ))
        };
        match out {
            Err(_) => fail(t, format!("PANIC {panic}")),
            Ok(Ok(Ok(()))) => {
                t.ok += 1;
                if must_refuse == Some(true) {
                    fail(t, "accepted an input that must be refused".into());
                }
            }
            Ok(Ok(Err(violated))) => {
                t.ok += 1;
                fail(t, format!("accepted, but {violated}"));
            }
            Ok(Err(msg)) => {
                t.err += 1;
                if must_refuse == Some(false) {
                    fail(t, format!("refused a valid input: {msg}"));
                }
                if !msg.contains(&given_text) {
                    fail(t, format!("the error does not name {given_text}: {msg}"));
                }
            }
        }
    };
    for (k, s) in r.seeds.iter().enumerate() {
        one(format!("seed file {k}"), s, Some(false), &mut t);
    }
    for (what, input, refuse) in &r.fixed {
        one(format!("case '{what}'"), input, Some(*refuse), &mut t);
    }
    let mut i = 0;
    while t.inputs < n {
        let mut rng = Rng::derive(seed, i as u64);
        let base = &r.seeds[rng.below(r.seeds.len())];
        let (input, what) = generate(&mut rng, base, r.kind);
        one(format!("case {i} ({what})"), &input, None, &mut t);
        i += 1;
    }
    let _ = std::fs::remove_dir_all(&dir);
    t
}

fn check_all(n: usize, print: bool) {
    let readers = readers();
    // two threads: the machine's other jobs keep their share
    let chunks: Vec<Vec<&Reader>> = vec![
        readers.iter().step_by(2).collect(),
        readers.iter().skip(1).step_by(2).collect(),
    ];
    let results: Vec<(&'static str, Tally)> = std::thread::scope(|s| {
        let hs: Vec<_> = chunks
            .into_iter()
            .map(|c| {
                s.spawn(move || {
                    c.into_iter()
                        .map(|r| (r.name, run_reader(r, n)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let (mut failures, mut total) = (Vec::new(), 0);
    for (name, t) in &results {
        let panics = t.failures.iter().filter(|f| f.contains(": PANIC ")).count();
        if print {
            // written to the process's stdout, past the test harness's
            // capture, so that the plain `-- --ignored` run shows the lines
            use std::io::Write;
            let _ = writeln!(
                std::io::stdout().lock(),
                "fuzz {name}: {} inputs, {} ok, {} err, {panics} panics",
                t.inputs,
                t.ok,
                t.err
            );
        }
        assert!(t.inputs >= n);
        total += t.failures.len();
        failures.extend(t.failures.iter().take(5).cloned());
    }
    assert!(
        failures.is_empty(),
        "{total} failures (at most 5 per reader shown):\n{}",
        failures.join("\n")
    );
}

#[test]
fn readers_never_panic_quick() {
    check_all(QUICK, false);
}

#[test]
#[ignore = "10 000 inputs per reader (a few minutes): cargo test --release --test fuzz_readers -- --ignored"]
fn readers_never_panic_full() {
    check_all(FULL, true);
}

// ---------------------------------------------------------------------------
// The readers and their invariants.

fn text_or<T>(
    b: &[u8],
    path: &Path,
    parse: impl Fn(&str, &Path) -> treadwear::Result<T>,
    read: impl Fn(&Path) -> treadwear::Result<T>,
) -> Result<T, String> {
    match std::str::from_utf8(b) {
        Ok(s) => parse(s, path),
        Err(_) => read(path),
    }
    .map_err(|e| e.to_string())
}

fn finite(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{what} = {v} is not finite"))
    }
}

fn positive(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} = {v} is not a positive number"))
    }
}

fn check(ok: bool, what: impl FnOnce() -> String) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(what())
    }
}

fn contour_ok(c: &Contour) -> Result<(), String> {
    check(c.points.len() >= MIN_CONTOUR_POINTS, || {
        format!("{} points", c.points.len())
    })?;
    for p in &c.points {
        finite("x", p[0])?;
        finite("y", p[1])?;
    }
    let m = c.points.len();
    check((0..m).all(|k| c.points[k] != c.points[(k + 1) % m]), || {
        "consecutive duplicate points".into()
    })?;
    check(c.signed_area() > 0.0, || {
        format!(
            "signed area {} (counter-clockwise and not empty expected)",
            c.signed_area()
        )
    })?;
    check(segments_cross(&c.points).is_none(), || {
        "segments cross".into()
    })
}

fn contour(b: &[u8], p: &Path) -> Outcome {
    let c = text_or(b, p, parse_contour_csv, read_contour_csv)?;
    Ok(contour_ok(&c))
}

fn csv_table<T>(
    b: &[u8],
    p: &Path,
    from: impl Fn(&CsvTable) -> treadwear::Result<T>,
    read: impl Fn(&Path) -> treadwear::Result<T>,
) -> Result<T, String> {
    text_or(b, p, |s, p| from(&CsvTable::parse(s, p)?), read)
}

fn friction(b: &[u8], p: &Path) -> Outcome {
    let t = csv_table(b, p, FrictionTable::from_table, FrictionTable::read)?;
    Ok((|| {
        check(!t.rows.is_empty(), || "no rows".into())?;
        for (k, r) in t.rows.iter().enumerate() {
            positive("pressure_mpa", r.pressure_mpa)?;
            positive("velocity_mm_s", r.velocity_mm_s)?;
            positive("mu", r.mu)?;
            for v in r.mu_std.iter().chain(&r.repetitions).chain(&r.extra) {
                finite("optional cell", *v)?;
            }
            check(r.extra.len() == t.extra_columns.len(), || {
                "extra cells".into()
            })?;
            check(
                !t.rows[..k].iter().any(|q| {
                    q.pressure_mpa == r.pressure_mpa && q.velocity_mm_s == r.velocity_mm_s
                }),
                || "a condition repeats".into(),
            )?;
        }
        // the friction map of a validated table is built without error
        let _ = t.map();
        Ok(())
    })())
}

fn wear(b: &[u8], p: &Path) -> Outcome {
    let t = csv_table(b, p, WearTable::from_table, WearTable::read)?;
    Ok((|| {
        check(!t.rows.is_empty(), || "no rows".into())?;
        for r in &t.rows {
            positive("pressure_mpa", r.pressure_mpa)?;
            positive("velocity_mm_s", r.velocity_mm_s)?;
            positive("sliding_distance_mm", r.sliding_distance_mm)?;
            finite("mass_loss_mg", r.mass_loss_mg)?;
            check(r.mass_loss_mg >= 0.0, || "negative mass loss".into())?;
            for v in r
                .mass_loss_std_mg
                .iter()
                .chain(&r.repetitions)
                .chain(&r.mu)
                .chain(&r.extra)
            {
                finite("optional cell", *v)?;
            }
            check(r.extra.len() == t.extra_columns.len(), || {
                "extra cells".into()
            })?;
        }
        Ok(())
    })())
}

fn mass(_: &[u8], p: &Path) -> Outcome {
    let m = MassSeries::read(p).map_err(|e| e.to_string())?;
    Ok((|| {
        for (k, r) in m.rows.iter().enumerate() {
            check(r.run >= 1, || "run 0".into())?;
            positive("sliding_distance_mm", r.sliding_distance_mm)?;
            finite("mass_loss_mg", r.mass_loss_mg)?;
            check(r.mass_loss_mg >= 0.0, || "negative mass loss".into())?;
            if k > 0 {
                check(r.run > m.rows[k - 1].run, || "runs not increasing".into())?;
            }
        }
        Ok(())
    })())
}

fn stress_stretch(_: &[u8], p: &Path) -> Outcome {
    let pts = treadwear::pipeline::fit::read_test_points(p).map_err(|e| e.to_string())?;
    Ok((|| {
        for q in &pts {
            positive("stretch", q.stretch)?;
            finite("nominal_stress_mpa", q.nominal_stress)?;
        }
        Ok(())
    })())
}

fn master_curve(_: &[u8], p: &Path) -> Outcome {
    let pts = treadwear::pipeline::fit::read_master_curve(p).map_err(|e| e.to_string())?;
    Ok((|| {
        for q in &pts {
            positive("frequency_hz", q.frequency_hz)?;
            positive("storage_mpa", q.storage)?;
            positive("loss_mpa", q.loss)?;
        }
        Ok(())
    })())
}

fn material_ok(m: &MaterialFile) -> Result<(), String> {
    let y = &m.yeoh;
    positive("yeoh.c10", y.c10)?;
    finite("yeoh.c20", y.c20)?;
    finite("yeoh.c30", y.c30)?;
    check(y.poisson > -1.0 && y.poisson < 0.5, || {
        format!("poisson = {}", y.poisson)
    })?;
    if let Some(d) = m.density_g_per_mm3 {
        positive("density_g_per_mm3", d)?;
    }
    if let Some(p) = &m.maxwell {
        check(
            !p.gamma().is_empty() && p.gamma().len() == p.tau().len(),
            || "maxwell lengths".into(),
        )?;
        for &g in p.gamma() {
            positive("maxwell.gamma", g)?;
        }
        check(p.gamma().iter().sum::<f64>() < 1.0, || {
            "sum of gamma >= 1".into()
        })?;
        for w in p.tau().windows(2) {
            check(w[0] > w[1], || "tau_s not descending".into())?;
        }
        for &t in p.tau() {
            positive("maxwell.tau_s", t)?;
        }
    }
    // a validated material builds (the reader's promise to `build`)
    let _ = m.build();
    Ok(())
}

fn material(b: &[u8], p: &Path) -> Outcome {
    let m = text_or(b, p, MaterialFile::parse, MaterialFile::read)?;
    Ok((|| {
        material_ok(&m)?;
        // to_toml writes what parse reads back, value for value
        let back = MaterialFile::parse(&m.to_toml(), p).map_err(|e| format!("round trip: {e}"))?;
        check(back == m, || "round trip changed the values".into())
    })())
}

fn campaign(_: &[u8], dir: &Path) -> Outcome {
    let keys = CampaignFile::read_block(dir).map_err(|e| e.to_string());
    let c = CampaignFile::read(dir).map_err(|e| e.to_string());
    let c = match (keys, c) {
        (Ok(k), Ok(c)) => (k, c),
        (Err(e), _) | (_, Err(e)) => return Err(e),
    };
    Ok((|| {
        if let Some(k) = c.0 {
            for v in [k.length_mm, k.width_mm, k.density_g_per_mm3]
                .into_iter()
                .flatten()
            {
                positive("block key", v)?;
            }
        }
        let (b, r) = (&c.1.block, &c.1.rig);
        for (what, v) in [
            ("block.length_mm", b.length_mm),
            ("block.width_mm", b.width_mm),
            ("block.height_mm", b.height_mm),
            ("block.density_g_per_mm3", b.density_g_per_mm3),
            ("rig.abrasive_track_mm", r.abrasive_track_mm),
            ("rig.acceleration_mm_s2", r.acceleration_mm_s2),
            ("rig.mu_aluminium", r.mu_aluminium),
            ("rig.aluminium_track_mm", r.aluminium_track_mm),
        ] {
            positive(what, v)?;
        }
        material_ok(&c.1.material)
    })())
}

fn test_toml(_: &[u8], dir: &Path) -> Outcome {
    let t = TestCase::read(dir).map_err(|e| e.to_string())?;
    Ok((|| {
        positive("pressure_mpa", t.pressure_mpa)?;
        positive("velocity_mm_s", t.velocity_mm_s)?;
        check(t.runs >= 1, || "runs = 0".into())?;
        if let Some(l) = t.photo.block_length_mm {
            positive("photo.block_length_mm", l)?;
        }
        for v in t.photo.top_y_px.iter().chain(&t.photo.seed_px).flatten() {
            finite("photo hint (px)", *v)?;
            check(*v >= 0.0, || format!("photo hint {v} px is negative"))?;
        }
        Ok(())
    })())
}

fn params(b: &[u8], p: &Path) -> Outcome {
    let s = text_or(b, p, StageParams::parse, StageParams::read)?;
    Ok((|| {
        for v in [
            s.photo.blue_min,
            s.photo.flood_tolerance,
            s.photo.contour_level,
        ]
        .into_iter()
        .flatten()
        {
            check((0.0..=1.0).contains(&v), || format!("{v} outside [0, 1]"))?;
        }
        if let Some(g) = s.photo.gaussian_sigma {
            positive("photo.gaussian_sigma", g as f64)?;
        }
        for v in [
            s.mesh.nx,
            s.mesh.ny,
            s.solver.max_newton,
            s.solver.max_augmentations,
        ]
        .into_iter()
        .flatten()
        {
            check(v >= 1, || "count 0".into())?;
        }
        for v in [
            s.mesh.smoothing_mm2,
            s.solver.penalty_mpa_per_mm,
            s.solver.gap_tol_mm,
            s.solver.tol_residual,
        ]
        .into_iter()
        .flatten()
        {
            positive("positive key", v)?;
        }
        for v in [
            s.mesh.min_scaled_jacobian,
            s.solver.min_increment,
            s.solver.max_increment,
        ]
        .into_iter()
        .flatten()
        {
            check(v > 0.0 && v <= 1.0, || format!("{v} outside (0, 1]"))?;
        }
        if let Some(w) = &s.wear {
            positive("wear.k_w", w.k_w)?;
            positive("wear.a_w", w.a_w)?;
        }
        // the validated tables apply to the stages' defaults
        let mut fe = treadwear::fe::Params::default();
        s.solver.apply(&mut fe);
        let mut photo = treadwear::photo::ContourParams::default();
        s.photo.apply(&mut photo);
        let mut mesh = treadwear::mesh::MeshParams::default();
        s.mesh.apply(&mut mesh);
        Ok(())
    })())
}

fn wear_law(_: &[u8], p: &Path) -> Outcome {
    let w = read_wear_law(p).map_err(|e| e.to_string())?;
    Ok((|| {
        positive("k_w", w.k_w)?;
        positive("a_w", w.a_w)?;
        for e in &w.extension {
            // An accepted extension is one the wear stage can evaluate.
            e.extension().check()?;
        }
        Ok(())
    })())
}

fn inp_2d(b: &[u8], p: &Path) -> Outcome {
    let m = text_or(b, p, read_inp, |p| {
        read_inp(&treadwear::io::read_text(p)?, p)
    })?;
    Ok((|| {
        check(!m.nodes.is_empty() && !m.elements.is_empty(), || {
            "empty mesh".into()
        })?;
        for n in &m.nodes {
            finite("x", n[0])?;
            finite("y", n[1])?;
        }
        let nn = m.nodes.len();
        check(m.elements.iter().flatten().all(|&i| i < nn), || {
            "an element names a node out of range".into()
        })?;
        check(
            m.node_sets
                .iter()
                .all(|(_, ids)| ids.iter().all(|&i| i < nn)),
            || "a node set names a node out of range".into(),
        )?;
        if let Some(g) = m.grid {
            check(
                (g.nx + 1) * (g.ny + 1) == nn && g.nx * g.ny == m.elements.len(),
                || "grid does not match the counts".into(),
            )?;
        }
        Ok(())
    })())
}

fn inp_3d(b: &[u8], p: &Path) -> Outcome {
    let m = text_or(b, p, read_inp_hex, |p| {
        read_inp_hex(&treadwear::io::read_text(p)?, p)
    })?;
    Ok((|| {
        check(!m.nodes.is_empty() && !m.elements.is_empty(), || {
            "empty mesh".into()
        })?;
        for n in &m.nodes {
            for &c in n {
                finite("coordinate", c)?;
            }
        }
        let nn = m.nodes.len();
        check(m.elements.iter().flatten().all(|&i| i < nn), || {
            "an element names a node out of range".into()
        })?;
        check(
            m.node_sets
                .iter()
                .all(|(_, ids)| ids.iter().all(|&i| i < nn)),
            || "a node set names a node out of range".into(),
        )?;
        if let (Some(g), Some(nz)) = (m.grid, m.layers) {
            check(
                (g.nx + 1) * (g.ny + 1) * (nz + 1) == nn && g.nx * g.ny * nz == m.elements.len(),
                || "grid does not match the counts".into(),
            )?;
        }
        Ok(())
    })())
}

fn photo(_: &[u8], p: &Path) -> Outcome {
    let img = read_photo(p).map_err(|e| e.to_string())?;
    let (w, h) = img.dimensions();
    Ok(check(
        w >= 1 && h >= 1 && (w as u64) * (h as u64) <= MAX_PHOTO_PIXELS,
        || format!("{w} x {h} px"),
    ))
}

// ----- seeds

/// The sample's ground-truth contours (mm) as contour CSV files: the full
/// before contour and every 8th point of the after contour.
fn contour_seeds() -> Vec<Vec<u8>> {
    let truth: serde_json::Value =
        serde_json::from_slice(&sample("lab-a/tests/p0.8-v10/truth.json")).unwrap();
    let pts = |key: &str, step: usize| -> Vec<[f64; 2]> {
        truth[key]
            .as_array()
            .unwrap()
            .iter()
            .step_by(step)
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect()
    };
    vec![
        write_contour_csv(&Contour::new(pts("before_contour_mm", 1)), None).into_bytes(),
        write_contour_csv(&Contour::new(pts("after_contour_mm", 8)), Some(4)).into_bytes(),
    ]
}

/// The sample's before photo, scaled down to 125 x 80 px, as PNG and JPEG.
fn photo_seeds() -> Vec<Vec<u8>> {
    let full = image::load_from_memory(&sample("lab-a/tests/p0.8-v10/before.png"))
        .unwrap()
        .to_rgb8();
    let small = image::imageops::resize(&full, 125, 80, image::imageops::FilterType::Triangle);
    let png = treadwear::io::png_bytes(&small, false).unwrap();
    let mut jpeg = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .encode_image(&small)
        .unwrap();
    vec![png, jpeg]
}

/// Stress-stretch data in the layout of `fit yeoh` (Treloar-style: three
/// modes), from the paper's Yeoh parameters.
fn stress_stretch_seed() -> Vec<u8> {
    use treadwear::material::{PAPER_C10, PAPER_C20, PAPER_C30};
    let dw = |i1: f64| {
        2.0 * (PAPER_C10 + 2.0 * PAPER_C20 * (i1 - 3.0) + 3.0 * PAPER_C30 * (i1 - 3.0).powi(2))
    };
    let mut s = String::from(
        "# mode: uniaxial, equibiaxial or pure_shear\nmode,stretch,nominal_stress_mpa\n",
    );
    for k in 0..12 {
        let l = 1.0 + 0.5 * k as f64;
        let i1 = l * l + 2.0 / l;
        s += &format!("uniaxial,{l},{:.6}\n", dw(i1) * (l - 1.0 / (l * l)));
        let i1 = 2.0 * l * l + 1.0 / l.powi(4);
        s += &format!("equibiaxial,{l},{:.6}\n", dw(i1) * (l - 1.0 / l.powi(5)));
        let i1 = l * l + 1.0 + 1.0 / (l * l);
        s += &format!("pure_shear,{l},{:.6}\n", dw(i1) * (l - 1.0 / l.powi(3)));
    }
    s.into_bytes()
}

/// The paper's Prony series as a master curve (`fit prony`'s input).
fn master_curve_seed() -> Vec<u8> {
    use treadwear::material::{Prony, PAPER_C10, PAPER_NU};
    let truth = Prony::paper();
    let e0 = 4.0 * PAPER_C10 * (1.0 + PAPER_NU) / truth.gamma_inf();
    let freqs: Vec<f64> = (0..=45)
        .map(|i| 10f64.powf(-3.0 + i as f64 / 5.0))
        .collect();
    let mut s = String::from("frequency_hz,storage_mpa,loss_mpa\n");
    for p in treadwear::identify::master_curve(&truth, e0, &freqs) {
        s += &format!("{},{},{}\n", p.frequency_hz, p.storage, p.loss);
    }
    s.into_bytes()
}

fn wear_law_seed() -> Vec<u8> {
    WearLawTable {
        k_w: 3.857e-4,
        a_w: 1.0,
        basis: WearBasis::Block,
        extension: vec![
            treadwear::config::ExtensionTable {
                covariate: "temperature_rise_c".into(),
                form: "exponential".into(),
                x0: 12.3,
                b: 0.018,
                c: None,
            },
            treadwear::config::ExtensionTable {
                covariate: "pressure_mpa".into(),
                form: "log_quadratic".into(),
                x0: 0.8,
                b: 0.2,
                c: Some(-0.1),
            },
        ],
    }
    .to_toml()
    .into_bytes()
}

/// `b` with its line `k` (1-based) replaced by `with`.
fn replace_line(b: &[u8], k: usize, with: &str) -> Vec<u8> {
    let (mut lines, trailing) = lines_of(b);
    lines[k - 1] = with.as_bytes().to_vec();
    join_lines(&lines, trailing)
}

fn readers() -> Vec<Reader> {
    let rect = QuadMesh::rectangle(30.0, 11.245, 8, 3);
    let hex = extrude(&rect, 20.0, 2).unwrap();
    let png = photo_seeds().remove(0);
    let mut png_header = png.clone();
    png_header.truncate(33);
    let reader = |name, kind, file_name, seeds, run| Reader {
        name,
        kind,
        seeds,
        fixed: Vec::new(),
        file_name,
        takes_dir: false,
        reads_file: true,
        beside: Vec::new(),
        run,
    };
    let text = |r: Reader| Reader {
        reads_file: false,
        ..r
    };
    let mut v = vec![
        Reader {
            fixed: vec![
                ("PNG claiming 100000 x 100000 px", png_with_size(&png, 100_000, 100_000), true),
                ("PNG claiming 12000 x 9000 px", png_with_size(&png, 12_000, 9_000), true),
                ("PNG claiming 0 x 80 px", png_with_size(&png, 0, 80), true),
                ("PNG claiming 4294967295 x 1 px", png_with_size(&png, u32::MAX, 1), true),
                ("JPEG claiming 65535 x 65535 px", jpeg_with_size(&photo_seeds()[1], 65_535, 65_535), true),
                ("PNG header only", png_header, true),
                ("empty file", Vec::new(), true),
                ("the full sample photo", sample("lab-a/tests/p0.8-v10/after.png"), false),
                ("the full sample photo, truncated", {
                    let mut b = sample("lab-a/tests/p0.8-v10/after.png");
                    b.truncate(b.len() / 2);
                    b
                }, true),
            ],
            ..reader("photo", Kind::Image, "photo.png", photo_seeds(), photo)
        },
        text(Reader {
            fixed: vec![(
                "a point at x = 1e308 mm (the area overflows)",
                replace_line(&contour_seeds()[1], 2, "1e308,-5.0"),
                true,
            )],
            ..reader("contour.csv", Kind::Csv, "contour.csv", contour_seeds(), contour)
        }),
        text(reader(
            "friction.csv",
            Kind::Csv,
            "friction.csv",
            vec![sample("lab-a/friction.csv")],
            friction,
        )),
        text(reader("wear.csv", Kind::Csv, "wear.csv", vec![sample("lab-a/wear.csv")], wear)),
        reader(
            "mass.csv",
            Kind::Csv,
            "mass.csv",
            vec![
                sample("lab-a/tests/p0.8-v10/mass.csv"),
                sample("lab-a/tests/p1.2-v100/mass.csv"),
            ],
            mass,
        ),
        reader(
            "stress-stretch csv (fit yeoh)",
            Kind::Csv,
            "treloar.csv",
            vec![stress_stretch_seed()],
            stress_stretch,
        ),
        reader(
            "master-curve csv (fit prony)",
            Kind::Csv,
            "master.csv",
            vec![master_curve_seed()],
            master_curve,
        ),
        Reader {
            takes_dir: true,
            beside: vec![("material.toml", sample("lab-a/material.toml"))],
            ..reader(
                "campaign.toml",
                Kind::Toml,
                "campaign.toml",
                vec![sample("lab-a/campaign.toml")],
                campaign,
            )
        },
        text(reader(
            "material.toml",
            Kind::Toml,
            "material.toml",
            vec![sample("lab-a/material.toml"), MaterialFile::paper().to_toml().into_bytes()],
            material,
        )),
        Reader {
            takes_dir: true,
            fixed: vec![
                ("negative top_y_px", b"pressure_mpa = 1\nvelocity_mm_s = 1\nruns = 1\n[photo]\ntop_y_px = [-10.0, 5.0]\n".to_vec(), true),
                ("NaN seed_px", b"pressure_mpa = 1\nvelocity_mm_s = 1\nruns = 1\n[photo]\nseed_px = [nan, 5.0]\n".to_vec(), true),
            ],
            ..reader(
                "test.toml",
                Kind::Toml,
                "test.toml",
                vec![
                    sample("lab-a/tests/p0.8-v10/test.toml"),
                    sample("lab-a/tests/p1.2-v100/test.toml"),
                ],
                test_toml,
            )
        },
        text(reader(
            "params.toml (--params)",
            Kind::Toml,
            "params.toml",
            vec![sample("params.toml")],
            params,
        )),
        reader("wear.toml (wear --wear)", Kind::Toml, "wear.toml", vec![wear_law_seed()], wear_law),
        Reader {
            fixed: vec![
                ("GENERATE over 2^64 ids", b"*NODE\n1, 0, 0\n2, 1, 0\n3, 1, 1\n4, 0, 1\n*ELEMENT, TYPE=CPE4\n1, 1, 2, 3, 4\n*NSET, NSET=TOP, GENERATE\n1, 18446744073709551615, 1\n".to_vec(), true),
                ("grid line overflowing the counts", b"** grid: nx = 18446744073709551615, ny = 18446744073709551615\n*NODE\n1, 0, 0\n2, 1, 0\n3, 1, 1\n4, 0, 1\n*ELEMENT, TYPE=CPE4\n1, 1, 2, 3, 4\n".to_vec(), true),
            ],
            reads_file: false,
            ..reader("mesh.inp (2D)", Kind::Inp, "mesh.inp", vec![write_inp(&rect).into_bytes()], inp_2d)
        },
        Reader {
            fixed: vec![
                ("grid line overflowing the counts", b"** grid: nx = 4294967296, ny = 4294967296, nz = 4294967296\n*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=C3D8\n1, 1, 1, 1, 1, 1, 1, 1, 1\n".to_vec(), true),
            ],
            reads_file: false,
            ..reader("mesh.inp (3D)", Kind::Inp, "mesh.inp", vec![write_inp_hex(&hex).into_bytes()], inp_3d)
        },
    ];
    v.shrink_to_fit();
    v
}
