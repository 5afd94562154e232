//! Seeded mutation of corpus inputs for the bounded runs under `cargo test`: the byte-level
//! moves of libFuzzer's default mutator (flip, set, erase, insert, duplicate, splice,
//! truncate) plus tokens that parsers of numbers and markup trip on. Written here because
//! the fuzzing crates' mutators need a nightly compiler or a C++ runtime.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Tokens inserted whole: extreme numbers, markup and quoting.
const TOKENS: &[&[u8]] = &[
    b"1e20",
    b"-1",
    b"0",
    b"1e-300",
    b"nan",
    b"inf",
    b"-0.0",
    b"18446744073709551615",
    b"\"",
    b"[",
    b"]",
    b"{",
    b"}",
    b"=",
    b"\n",
    b"<",
    b">",
    b"</",
    b"/>",
    b"<link name=\"x\">",
    b"<joint",
    b"\xef\xbb\xbf",
    b"\0",
    b"\xff\xff\xff\xff",
    b"\x89MCAP0\r\n",
    b"null",
    b"the",
    b"nut",
    b"stud",
];

/// A mutator drawing from one seed.
pub struct Mutator {
    rng: ChaCha8Rng,
}

impl Mutator {
    /// A mutator seeded with `seed`.
    pub fn new(seed: u64) -> Mutator {
        Mutator { rng: ChaCha8Rng::seed_from_u64(seed) }
    }

    /// A mutation of `input`: one to four moves, with `other` as the splice partner.
    pub fn mutate(&mut self, input: &[u8], other: &[u8]) -> Vec<u8> {
        let mut data = input.to_vec();
        let moves = self.rng.random_range(1..=4);
        for _ in 0..moves {
            self.one_move(&mut data, other);
        }
        data
    }

    fn at(&mut self, len: usize) -> usize {
        if len == 0 { 0 } else { self.rng.random_range(0..len) }
    }

    fn one_move(&mut self, data: &mut Vec<u8>, other: &[u8]) {
        let len = data.len();
        match self.rng.random_range(0..8) {
            0 if len > 0 => {
                let i = self.at(len);
                data[i] ^= 1 << self.rng.random_range(0..8);
            }
            1 if len > 0 => {
                let i = self.at(len);
                data[i] = [0u8, 0xff, 0x7f, 0x80, b'9'][self.rng.random_range(0..5)];
            }
            2 if len > 0 => {
                let i = self.at(len);
                let n = self.rng.random_range(1..=len.min(64)).min(len - i);
                data.drain(i..i + n);
            }
            3 => {
                let i = self.at(len + 1);
                let token = TOKENS[self.rng.random_range(0..TOKENS.len())];
                data.splice(i..i, token.iter().copied());
            }
            4 if len > 0 => {
                let i = self.at(len);
                let n = self.rng.random_range(1..=(len - i).min(256));
                let copy = data[i..i + n].to_vec();
                let j = self.at(len + 1);
                data.splice(j..j, copy);
            }
            5 if !other.is_empty() => {
                let i = self.at(len + 1);
                let j = self.at(other.len());
                let n = self.rng.random_range(1..=(other.len() - j).min(512));
                data.truncate(i);
                data.extend_from_slice(&other[j..j + n]);
            }
            6 if len > 0 => {
                let i = self.at(len);
                data.truncate(i);
            }
            _ => {
                let i = self.at(len + 1);
                let bytes: Vec<u8> = (0..self.rng.random_range(1..8)).map(|_| self.rng.random()).collect();
                data.splice(i..i, bytes);
            }
        }
    }
}
