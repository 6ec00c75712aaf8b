//! The identifiers of Rust source, with comments, strings and character
//! literals left out, so that `cargo xtask tidy` can tell where a crate is
//! named in code (`use parry3d_f64::glam::DVec3`) from where the prose
//! mentions it (`//! speaks parry's glam types`).
//!
//! Also where those sources are ([`rust_files`]).
//!
//! The module check ([`super::modules`]) reads paths (`crate::a::{b, c}`),
//! so the same lexer also gives the punctuation between the words
//! ([`tokens`]).
//!
//! A small lexer rather than `syn`: only words and where they are matter,
//! and xtask stays quick to build.

use std::path::{Path, PathBuf};

use anyhow::Context;

/// A token of the code and the 1-based line it is on: an identifier, or a
/// punctuation mark (`::` as one token, any other mark a character each).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Word {
    /// The token as written.
    pub text: String,
    /// Its line, 1-based.
    pub line: usize,
}

impl Word {
    /// Whether the token is an identifier (or keyword) rather than
    /// punctuation.
    #[must_use]
    pub fn is_identifier(&self) -> bool {
        self.text
            .starts_with(|c: char| c.is_alphanumeric() || c == '_')
    }
}

/// The identifiers of `source` in order, outside comments (line, block
/// and nested block comments, doc comments), string literals (plain, byte,
/// C and raw) and character literals. Keywords are identifiers here too;
/// numbers are not.
#[must_use]
pub fn words(source: &str) -> Vec<Word> {
    tokens(source)
        .into_iter()
        .filter(Word::is_identifier)
        .collect()
}

/// The tokens of `source` in order: its [`words`] and, between them, its
/// punctuation, with comments, literals (numbers too) and whitespace left
/// out. `::` is one token, so that a path reads as word, `::`, word.
#[must_use]
pub fn tokens(source: &str) -> Vec<Word> {
    let chars: Vec<char> = source.chars().collect();
    let mut lexer = Lexer {
        chars: &chars,
        at: 0,
        line: 1,
    };
    let mut words = Vec::new();
    while let Some(c) = lexer.peek(0) {
        if c == '/' && lexer.peek(1) == Some('/') {
            lexer.skip_while(|c| c != '\n');
        } else if c == '/' && lexer.peek(1) == Some('*') {
            lexer.skip_block_comment();
        } else if c == '"' {
            lexer.skip_string();
        } else if c == '\'' {
            lexer.skip_char_or_lifetime_quote();
        } else if c.is_alphanumeric() || c == '_' {
            let line = lexer.line;
            let start = lexer.at;
            lexer.skip_while(|c| c.is_alphanumeric() || c == '_');
            let text: String = chars[start..lexer.at].iter().collect();
            if matches!(text.as_str(), "r" | "br" | "cr") && lexer.at_raw_string() {
                lexer.skip_raw_string();
            } else if matches!(text.as_str(), "b" | "c") && lexer.peek(0) == Some('"') {
                // A byte or C string: its prefix is no word, the loop skips the rest.
            } else if !c.is_ascii_digit() {
                words.push(Word { text, line });
            }
        } else if c == ':' && lexer.peek(1) == Some(':') {
            words.push(Word {
                text: "::".to_owned(),
                line: lexer.line,
            });
            lexer.bump();
            lexer.bump();
        } else {
            if !c.is_whitespace() {
                words.push(Word {
                    text: c.to_string(),
                    line: lexer.line,
                });
            }
            lexer.bump();
        }
    }
    words
}

/// The `.rs` files under `root`, sorted, leaving out `target` directories
/// and hidden ones.
///
/// # Errors
/// When a directory cannot be listed.
pub fn rust_files(root: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in
            std::fs::read_dir(&dir).with_context(|| format!("cannot list {}", dir.display()))?
        {
            let path = entry?.path();
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            let skipped = name
                .as_deref()
                .is_none_or(|n| n == "target" || n.starts_with('.'));
            if path.is_dir() && !skipped {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    Ok(files)
}

struct Lexer<'a> {
    chars: &'a [char],
    at: usize,
    line: usize,
}

impl Lexer<'_> {
    fn peek(&self, ahead: usize) -> Option<char> {
        self.chars.get(self.at + ahead).copied()
    }

    fn bump(&mut self) {
        if self.peek(0) == Some('\n') {
            self.line += 1;
        }
        self.at += 1;
    }

    fn skip_while(&mut self, keep: impl Fn(char) -> bool) {
        while self.peek(0).is_some_and(&keep) {
            self.bump();
        }
    }

    /// From `/*` past its matching `*/` (block comments nest in Rust).
    fn skip_block_comment(&mut self) {
        let mut depth = 0_usize;
        while let Some(c) = self.peek(0) {
            if c == '/' && self.peek(1) == Some('*') {
                depth += 1;
                self.bump();
            } else if c == '*' && self.peek(1) == Some('/') {
                depth -= 1;
                self.bump();
                if depth == 0 {
                    self.bump();
                    return;
                }
            }
            self.bump();
        }
    }

    /// From the opening `"` past the closing one, escapes included.
    fn skip_string(&mut self) {
        self.bump();
        while let Some(c) = self.peek(0) {
            self.bump();
            match c {
                '\\' => self.bump(),
                '"' => return,
                _ => {}
            }
        }
    }

    /// A character literal (`'x'`, `'\n'`, `'\u{1F600}'`), a lifetime or a
    /// label (`'a`), skipped whole.
    fn skip_char_or_lifetime_quote(&mut self) {
        self.bump();
        if self.peek(0) == Some('\\') {
            self.skip_while(|c| c != '\'');
            self.bump();
        } else if self.peek(1) == Some('\'') {
            self.bump();
            self.bump();
        } else {
            self.skip_while(|c| c.is_alphanumeric() || c == '_');
        }
    }

    /// After an `r`, `br` or `cr`: `#`s then `"` open a raw string.
    fn at_raw_string(&self) -> bool {
        let hashes = self.chars[self.at..]
            .iter()
            .take_while(|c| **c == '#')
            .count();
        self.peek(hashes) == Some('"')
    }

    /// From the `#`s of a raw string past its closing `"` and as many `#`s.
    fn skip_raw_string(&mut self) {
        let mut hashes = 0;
        while self.peek(0) == Some('#') {
            hashes += 1;
            self.bump();
        }
        self.bump();
        while self.peek(0).is_some() {
            if self.peek(0) == Some('"') && (1..=hashes).all(|k| self.peek(k) == Some('#')) {
                for _ in 0..=hashes {
                    self.bump();
                }
                return;
            }
            self.bump();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(source: &str) -> Vec<String> {
        words(source).into_iter().map(|w| w.text).collect()
    }

    #[test]
    fn code_words_are_found_with_their_lines() {
        let source = "use parry3d_f64::glam::DVec3;\nfn f() -> DVec3 { pose_to_glam(x) }\n";
        assert_eq!(
            words(source)
                .iter()
                .filter(|w| w.text == "glam" || w.text == "pose_to_glam")
                .map(|w| (w.text.as_str(), w.line))
                .collect::<Vec<_>>(),
            [("glam", 1), ("pose_to_glam", 2)]
        );
    }

    #[test]
    fn comments_and_literals_are_not_code() {
        let source = r####"
            //! speaks glam
            /// glam::DVec3
            /* glam /* nested glam */ still glam */
            let a = "glam::X \" glam";
            let b = b"glam"; let c = c"glam";
            let c = r#"glam " glam"#;
            let d = br##"glam "# glam"##;
            let e = '"'; let f = '\''; let g = '\u{67}';
            fn h<'glam>(x: &'glam str) -> u8 { 1e3 as u8 }
            after
        "####;
        assert_eq!(
            texts(source),
            [
                "let", "a", "let", "b", "let", "c", "let", "c", "let", "d", "let", "e", "let", "f",
                "let", "g", "fn", "h", "x", "str", "u8", "as", "u8", "after"
            ]
        );
        // Lines are counted inside what is skipped.
        let last = words(source).pop().expect("a word");
        assert_eq!(last.line, 11);
    }

    #[test]
    fn tokens_keep_the_punctuation_of_paths() {
        let source = "use crate::{a::B, c}; // crate::d\nlet x = \"crate::e\"; f::<u8>(1.5);";
        let all: Vec<String> = tokens(source).into_iter().map(|w| w.text).collect();
        assert_eq!(
            all,
            [
                "use", "crate", "::", "{", "a", "::", "B", ",", "c", "}", ";", "let", "x", "=",
                ";", "f", "::", "<", "u8", ">", "(", ".", ")", ";"
            ]
        );
    }
}
