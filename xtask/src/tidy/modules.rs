//! No module import cycles inside a crate: the module files of a crate's
//! `src/` tree, and which of them names which, form a graph without cycles,
//! so that each crate's modules are layered the way its crates are.
//!
//! - **Nodes** are the module files of one crate target, found by following
//!   `mod x;` from its root (`lib.rs`, `main.rs`, `bin/*.rs`: module
//!   `crate`): `x.rs` or `x/mod.rs` is module `x`, `x/y.rs` is `x::y`. An
//!   inline `mod m { ... }` (say `#[cfg(test)] mod tests`) belongs to the
//!   file it is written in.
//! - **Edges**: a path in code (not in comments or strings, [`sources`]) that
//!   starts with `crate::`, `super::`, `self::`, a child module's name or a
//!   module imported by `use` names the deepest module file it reaches
//!   (`crate::report::record::X` is `report/record.rs` if that file exists,
//!   else `report.rs`); `use` trees with brace groups name each of their
//!   leaves. A path through a named re-export (`pub use a::X;`, then
//!   `crate::X`) reaches the file the item comes from (`a.rs`), so that a
//!   facade does not hide a cycle behind it (and `a` naming its own `X` as
//!   `crate::X` names itself); glob re-exports are not followed.
//! - **Not edges**: a file naming itself (a test module's `use super::*`),
//!   and a parent's facade: its `mod child;` and its public re-exports (`pub
//!   use`, `pub(crate) use`, ...) of what lies under it. Any other naming of
//!   a child (`child::helper()`, a private `use child::X`) is an edge.
//! - **A cycle** is a strongly connected component of more than one file
//!   (Tarjan). Each is one problem: the crate, one concrete cycle through the
//!   component as `file:line` steps (the first line of that file naming the
//!   next file, `(test)` when only `#[cfg(test)] mod` code does; a cycle
//!   without such steps is shown if there is one), and the number of files
//!   in the component, naming those off the path.
//!
//! A reading of tokens rather than of Rust's name resolution: paths through
//! glob imports or macros are not followed, so an edge may be missed, but an
//! edge reported is a line that names the other file.

use std::collections::btree_map::Entry;
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::path::Path;

use anyhow::Context;

use super::sources::{self, Word};

/// A crate's sources: each `.rs` file under its `src/`, by its path relative
/// to `src/` with `/` separators (`report/record.rs`), to its text.
pub type Sources = BTreeMap<String, String>;

/// A module path from the crate root, without `crate` (`["report",
/// "record"]`; the root is empty).
type ModulePath = Vec<String>;

/// The sources of the crate whose `src/` is `src` (none when there is none).
///
/// # Errors
/// When a directory or a file under `src` cannot be read.
pub fn read(src: &Path) -> anyhow::Result<Sources> {
    let mut sources = Sources::new();
    if !src.is_dir() {
        return Ok(sources);
    }
    for file in sources::rust_files(src)? {
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let relative = file.strip_prefix(src).unwrap_or(&file);
        // `/` on every platform: module paths are written with it.
        let key = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy())
            .collect::<Vec<_>>()
            .join("/");
        sources.insert(key, text);
    }
    Ok(sources)
}

/// One problem per module import cycle of the crate `krate`, whose sources
/// are `sources`; empty when its modules are layered. Sorted.
#[must_use]
pub fn cycles(krate: &str, sources: &Sources) -> Vec<String> {
    let parsed: BTreeMap<&str, Syntax> = sources
        .iter()
        .map(|(path, text)| (path.as_str(), parse(text)))
        .collect();
    let mut problems = BTreeSet::new();
    for root in roots(sources) {
        let tree = Tree::build(root, &parsed);
        let graph = tree.edges(&parsed);
        for component in strongly_connected(&graph) {
            problems.insert(describe(krate, &tree, &graph, &component));
        }
    }
    problems.into_iter().collect()
}

/// The crate roots among the sources: a library, a binary, each of `bin/`.
/// Each is a crate of its own, with its own module tree.
fn roots(sources: &Sources) -> Vec<&str> {
    sources
        .keys()
        .map(String::as_str)
        .filter(|p| {
            matches!(*p, "lib.rs" | "main.rs")
                || p.strip_prefix("bin/").is_some_and(|rest| {
                    rest.ends_with(".rs") && (!rest.contains('/') || rest.ends_with("/main.rs"))
                })
        })
        .collect()
}

// ---------------------------------------------------------------------------
// What one file says: its module declarations and the paths it names.

/// The items of one file that matter here.
#[derive(Debug, Default)]
struct Syntax {
    /// `mod x;` declarations: a child in a file of its own.
    file_modules: Vec<Scoped>,
    /// `mod x { ... }`: a child written inline, its scope included.
    inline_modules: Vec<Vec<String>>,
    /// Every path that may name a module, in order.
    references: Vec<Reference>,
}

/// A name declared inside a file's inline modules `scope`.
#[derive(Debug)]
struct Scoped {
    scope: Vec<String>,
    name: String,
}

/// A path written in a file.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Reference {
    /// The inline modules it is written in (empty: the file's own module).
    scope: Vec<String>,
    /// Its segments as written: `["crate", "a", "X"]`, `["super", "*"]`.
    segments: Vec<String>,
    /// Its line, 1-based.
    line: usize,
    /// Whether it is inside a `#[cfg(test)]` inline module.
    test: bool,
    /// `Some` for a `use` leaf: how it is imported.
    import: Option<Import>,
}

/// How a `use` leaf imports its path.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Import {
    /// The name it binds (the last segment or its `as`), `*` for a glob.
    name: String,
    /// Whether the `use` is public (`pub`, `pub(crate)`, `pub(super)`): a
    /// re-export.
    public: bool,
}

/// The tokens of a file, read once from the start.
struct Parser {
    tokens: Vec<Word>,
    at: usize,
    syntax: Syntax,
    /// The inline modules open at `at`: name, brace depth outside it, test.
    open: Vec<(String, usize, bool)>,
    depth: usize,
}

/// The module declarations and paths of one file's `text`.
fn parse(text: &str) -> Syntax {
    let mut parser = Parser {
        tokens: sources::tokens(text),
        at: 0,
        syntax: Syntax::default(),
        open: Vec::new(),
        depth: 0,
    };
    while parser.at < parser.tokens.len() {
        parser.step();
    }
    parser.syntax
}

impl Parser {
    fn text(&self, ahead: usize) -> &str {
        self.tokens
            .get(self.at + ahead)
            .map_or("", |w| w.text.as_str())
    }

    fn scope(&self) -> Vec<String> {
        self.open.iter().map(|(name, ..)| name.clone()).collect()
    }

    fn in_test(&self) -> bool {
        self.open.iter().any(|(.., test)| *test)
    }

    /// Reads the item or token at `at` and moves past it.
    fn step(&mut self) {
        let token = self.text(0).to_owned();
        let previous = self.at.checked_sub(1).map_or("", |i| &self.tokens[i].text);
        // A path's first segment: not a later one, not a method or field.
        let starts_path = self.text(1) == "::"
            && previous != "::"
            && previous != "."
            && self.tokens[self.at].is_identifier();
        match token.as_str() {
            "{" => {
                self.depth += 1;
                self.at += 1;
            }
            "}" => {
                self.depth = self.depth.saturating_sub(1);
                if self.open.last().is_some_and(|(_, d, _)| *d == self.depth) {
                    self.open.pop();
                }
                self.at += 1;
            }
            // `pub(in crate::a)` names where an item is visible, no module it uses.
            "pub" if self.text(1) == "(" => self.skip_parenthesised(1),
            "mod" => self.module(),
            // `use<'a>` is a precise capture (`impl Trait + use<'a>`), no import.
            "use" if self.text(1) != "<" => self.use_item(),
            _ if starts_path => self.path(),
            _ => self.at += 1,
        }
    }

    /// From `pub` at `at`, past the `( ... )` `ahead` tokens on.
    fn skip_parenthesised(&mut self, ahead: usize) {
        self.at += ahead;
        let mut depth = 0_usize;
        while self.at < self.tokens.len() {
            match self.text(0) {
                "(" => depth += 1,
                ")" => depth = depth.saturating_sub(1),
                _ => {}
            }
            self.at += 1;
            if depth == 0 {
                return;
            }
        }
    }

    /// `mod x;` (a file) or `mod x {` (inline, opened here).
    fn module(&mut self) {
        let name = self.text(1).to_owned();
        match self.text(2) {
            ";" => self.syntax.file_modules.push(Scoped {
                scope: self.scope(),
                name,
            }),
            "{" => {
                let test = self.in_test() || self.has_cfg_test();
                self.open.push((name, self.depth, test));
                self.syntax.inline_modules.push(self.scope());
            }
            _ => {}
        }
        self.at += 2;
    }

    /// Whether the attributes before the item at `at` (`mod`, after its
    /// visibility) hold `#[cfg(test)]`.
    fn has_cfg_test(&self) -> bool {
        let text = |i: usize| self.tokens[i].text.as_str();
        let mut i = self.at;
        // Back over the visibility: `pub`, `pub(crate)`, `pub(in a::b)`.
        if i > 0 && text(i - 1) == ")" {
            while i > 0 && text(i - 1) != "(" {
                i -= 1;
            }
            i = i.saturating_sub(1);
        }
        if i > 0 && text(i - 1) == "pub" {
            i -= 1;
        }
        // Back over each `#[ ... ]`, looking for `cfg(test)`.
        while i > 0 && text(i - 1) == "]" {
            let end = i - 1;
            let mut start = end;
            while start > 0 && text(start) != "[" {
                start -= 1;
            }
            let inside: Vec<&str> = (start + 1..end).map(text).collect();
            if inside == ["cfg", "(", "test", ")"] {
                return true;
            }
            if start == 0 || text(start - 1) != "#" {
                return false;
            }
            i = start - 1;
        }
        false
    }

    /// Whether the `use` at `at` is public: `pub use`, `pub(crate) use`.
    fn use_is_public(&self) -> bool {
        let text = |i: usize| self.tokens[i].text.as_str();
        let mut i = self.at;
        if i > 0 && text(i - 1) == ")" {
            while i > 0 && text(i - 1) != "(" {
                i -= 1;
            }
            i = i.saturating_sub(1);
        }
        i > 0 && text(i - 1) == "pub"
    }

    /// A `use` item from its keyword past its `;`: one reference per leaf.
    fn use_item(&mut self) {
        let public = self.use_is_public();
        self.at += 1;
        let mut leaves = Vec::new();
        self.use_tree(&[], &mut leaves);
        for (segments, name, line) in leaves {
            self.syntax.references.push(Reference {
                scope: self.scope(),
                segments,
                line,
                test: self.in_test(),
                import: Some(Import { name, public }),
            });
        }
        // Past the `;` (or whatever ended a tree this reading does not know).
        while self.at < self.tokens.len() && self.text(0) != ";" {
            self.at += 1;
        }
        self.at += 1;
    }

    /// One use tree at `at` under `prefix`: `a::b`, `a::b as c`, `a::*`,
    /// `a::{...}`, `{...}`. Pushes each leaf: its path, the name it binds,
    /// its line.
    fn use_tree(&mut self, prefix: &[String], leaves: &mut Vec<(Vec<String>, String, usize)>) {
        let mut path = prefix.to_vec();
        if self.text(0) == "::" {
            self.at += 1;
        }
        loop {
            let line = self.tokens.get(self.at).map_or(0, |w| w.line);
            match self.text(0) {
                "{" => {
                    self.at += 1;
                    while !matches!(self.text(0), "}" | ";" | "") {
                        let before = self.at;
                        self.use_tree(&path, leaves);
                        if self.text(0) == "," || self.at == before {
                            self.at += 1;
                        }
                    }
                    if self.text(0) == "}" {
                        self.at += 1;
                    }
                    return;
                }
                "*" => {
                    self.at += 1;
                    path.push("*".to_owned());
                    leaves.push((path, "*".to_owned(), line));
                    return;
                }
                _ if self.tokens.get(self.at).is_some_and(Word::is_identifier) => {
                    path.push(self.text(0).to_owned());
                    self.at += 1;
                    if self.text(0) == "::" {
                        self.at += 1;
                        continue;
                    }
                    let mut name = path.last().cloned().unwrap_or_default();
                    if self.text(0) == "as" {
                        name = self.text(1).to_owned();
                        self.at += 2;
                    }
                    // `a::{self}` imports `a` itself.
                    if path.last().is_some_and(|s| s == "self") && path.len() > 1 {
                        path.pop();
                        if name == "self" {
                            name = path.last().cloned().unwrap_or_default();
                        }
                    }
                    leaves.push((path, name, line));
                    return;
                }
                // Not a use tree this reading knows: leave it to the caller.
                _ => return,
            }
        }
    }

    /// A path in code from its first segment: `crate::a::f`, `child::g`.
    fn path(&mut self) {
        let line = self.tokens[self.at].line;
        let mut segments = vec![self.text(0).to_owned()];
        self.at += 1;
        while self.text(0) == "::"
            && self
                .tokens
                .get(self.at + 1)
                .is_some_and(Word::is_identifier)
        {
            segments.push(self.text(1).to_owned());
            self.at += 2;
        }
        self.syntax.references.push(Reference {
            scope: self.scope(),
            segments,
            line,
            test: self.in_test(),
            import: None,
        });
    }
}

// ---------------------------------------------------------------------------
// A crate's module tree, and the files its paths name.

/// The module tree of one crate root.
struct Tree<'a> {
    /// The module files, in the order found: path relative to `src/`, module.
    files: Vec<(&'a str, ModulePath)>,
    /// Every module, file or inline, to the file it is in.
    modules: BTreeMap<ModulePath, usize>,
    /// Named public re-exports: module, name, to the absolute path of what
    /// it re-exports.
    reexports: BTreeMap<(ModulePath, String), ModulePath>,
    /// Modules imported by name (`use crate::report;`): the module written
    /// in, the name, to the module.
    aliases: BTreeMap<(ModulePath, String), ModulePath>,
}

/// The most re-exports a path is followed through (a bound on a loop of
/// `pub use`s, which rustc would reject anyway).
const MAX_REEXPORTS: usize = 8;

impl<'a> Tree<'a> {
    /// The tree under `root`, following `mod x;` through `parsed` (files
    /// declared but missing are left out), with the re-exports and module
    /// imports of its files.
    fn build(root: &'a str, parsed: &'a BTreeMap<&'a str, Syntax>) -> Self {
        let mut tree = Tree {
            files: Vec::new(),
            modules: BTreeMap::new(),
            reexports: BTreeMap::new(),
            aliases: BTreeMap::new(),
        };
        let mut queue = VecDeque::from([(root, ModulePath::new())]);
        while let Some((path, module)) = queue.pop_front() {
            let (Some(syntax), false) = (parsed.get(path), tree.modules.contains_key(&module))
            else {
                continue;
            };
            let file = tree.files.len();
            tree.files.push((path, module.clone()));
            tree.modules.insert(module.clone(), file);
            for scope in &syntax.inline_modules {
                tree.modules.insert(join(&module, scope), file);
            }
            for child in &syntax.file_modules {
                let dir = children_dir(path, root, &child.scope);
                let candidates = [
                    format!("{dir}{}.rs", child.name),
                    format!("{dir}{}/mod.rs", child.name),
                ];
                if let Some((found, _)) = candidates
                    .iter()
                    .find_map(|c| parsed.get_key_value(c.as_str()))
                {
                    let mut child_module = join(&module, &child.scope);
                    child_module.push(child.name.clone());
                    queue.push_back((found, child_module));
                }
            }
        }
        tree.read_imports(parsed);
        tree
    }

    /// The re-exports and module imports of every file, once all modules
    /// are known (an import names a module only if it is one).
    fn read_imports(&mut self, parsed: &BTreeMap<&str, Syntax>) {
        for file in 0..self.files.len() {
            let (path, module) = self.files[file].clone();
            for r in &parsed[path].references {
                let Some(import) = r.import.as_ref().filter(|i| i.name != "*") else {
                    continue;
                };
                let scope = join(&module, &r.scope);
                let Some(target) = self.absolute(&scope, &r.segments) else {
                    continue;
                };
                let key = (scope, import.name.clone());
                if import.public {
                    self.reexports.insert(key.clone(), target.clone());
                }
                if self.modules.contains_key(&target) {
                    self.aliases.insert(key, target);
                }
            }
        }
    }

    /// The absolute module path of `segments` written in module `scope`, or
    /// `None` when they start elsewhere (another crate, a type, a value).
    fn absolute(&self, scope: &[String], segments: &[String]) -> Option<ModulePath> {
        let (first, rest) = segments.split_first()?;
        let mut base = match first.as_str() {
            "crate" => return Some(rest.to_vec()),
            "self" => scope.to_vec(),
            "super" => {
                // `super::super::...`: one module up per `super`.
                let ups = segments.iter().take_while(|s| *s == "super").count();
                let base = scope.get(..scope.len().checked_sub(ups)?)?.to_vec();
                return Some(join(&base, &segments[ups..]));
            }
            _ => return self.relative(scope, first).map(|base| join(&base, rest)),
        };
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// What a path's first segment `name` is in `scope`: a child module, or
    /// a module imported by name. Inline modules (a test module with `use
    /// super::*`) see the names of the modules around them in their file
    /// too: a loose reading of glob imports.
    fn relative(&self, scope: &[String], name: &str) -> Option<ModulePath> {
        let file = *self.modules.get(scope)?;
        let file_depth = self.files[file].1.len();
        (file_depth..=scope.len()).rev().find_map(|depth| {
            let around = &scope[..depth];
            let mut child = around.to_vec();
            child.push(name.to_owned());
            if self.modules.contains_key(&child) {
                return Some(child);
            }
            self.aliases
                .get(&(around.to_vec(), name.to_owned()))
                .cloned()
        })
    }

    /// The file the absolute path `path` names: that of its deepest module,
    /// through the named re-exports of that module.
    fn file_of(&self, path: &[String]) -> usize {
        let mut path = path.to_vec();
        let mut hops = 0;
        loop {
            // The root is a module, so some prefix is.
            let depth = (0..=path.len())
                .rev()
                .find(|d| self.modules.contains_key(&path[..*d]))
                .unwrap_or(0);
            let through = path
                .get(depth)
                .and_then(|name| self.reexports.get(&(path[..depth].to_vec(), name.clone())));
            match through {
                // Not `pub use self::X` of an item of its own, which leads nowhere.
                Some(target) if hops < MAX_REEXPORTS && target[..] != path[..=depth] => {
                    path = join(target, &path[depth + 1..]);
                    hops += 1;
                }
                _ => return self.modules[&path[..depth]],
            }
        }
    }

    /// The edges between the files of the tree: from a file to each file it
    /// names, with where it first does.
    fn edges(&self, parsed: &BTreeMap<&str, Syntax>) -> Graph {
        let mut graph = Graph::new();
        for (file, (path, module)) in self.files.iter().enumerate() {
            let edges = graph.entry(file).or_default();
            for r in &parsed[path].references {
                let scope = join(module, &r.scope);
                let Some(target) = self.absolute(&scope, &r.segments) else {
                    continue;
                };
                let facade = r.import.as_ref().is_some_and(|i| i.public)
                    && target.len() > module.len()
                    && target.starts_with(module);
                let to = self.file_of(&target);
                if facade || to == file {
                    continue;
                }
                let seen = Seen {
                    line: r.line,
                    test_only: r.test,
                };
                edges
                    .entry(to)
                    .and_modify(|s| s.merge(seen))
                    .or_insert(seen);
            }
        }
        graph
    }
}

/// `base` followed by `more`.
fn join(base: &[String], more: &[String]) -> ModulePath {
    base.iter().chain(more).cloned().collect()
}

/// The directory (relative to `src/`, ending in `/` unless empty) of the
/// files of the modules declared by `mod x;` in file `path`, inside its
/// inline modules `scope`: beside a root or `mod.rs`, else in the directory
/// named after the file.
fn children_dir(path: &str, root: &str, scope: &[String]) -> String {
    let mut dir = if path == root || path.ends_with("/mod.rs") {
        path.rsplit_once('/')
            .map_or_else(String::new, |(d, _)| format!("{d}/"))
    } else {
        format!("{}/", path.trim_end_matches(".rs"))
    };
    for inline in scope {
        dir.push_str(inline);
        dir.push('/');
    }
    dir
}

// ---------------------------------------------------------------------------
// Cycles: the strongly connected components of the file graph.

/// Where a file first names another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Seen {
    /// The first line naming it outside test modules if any, else the first
    /// line in them.
    line: usize,
    /// Whether only `#[cfg(test)]` inline modules name it.
    test_only: bool,
}

impl Seen {
    fn merge(&mut self, other: Self) {
        if self.test_only && !other.test_only {
            *self = other;
        }
    }
}

/// Each file (by index in [`Tree::files`]) to the files it names.
type Graph = BTreeMap<usize, BTreeMap<usize, Seen>>;

/// The components of more than one file of `graph` (Tarjan's algorithm),
/// each as its files.
fn strongly_connected(graph: &Graph) -> Vec<BTreeSet<usize>> {
    struct Tarjan<'g> {
        graph: &'g Graph,
        index: BTreeMap<usize, usize>,
        low: BTreeMap<usize, usize>,
        stack: Vec<usize>,
        on_stack: BTreeSet<usize>,
        components: Vec<BTreeSet<usize>>,
    }
    impl Tarjan<'_> {
        fn visit(&mut self, v: usize) {
            let i = self.index.len();
            self.index.insert(v, i);
            self.low.insert(v, i);
            self.stack.push(v);
            self.on_stack.insert(v);
            let graph = self.graph;
            for &w in graph.get(&v).into_iter().flat_map(BTreeMap::keys) {
                if !self.index.contains_key(&w) {
                    self.visit(w);
                    let low = self.low[&v].min(self.low[&w]);
                    self.low.insert(v, low);
                } else if self.on_stack.contains(&w) {
                    let low = self.low[&v].min(self.index[&w]);
                    self.low.insert(v, low);
                }
            }
            if self.low[&v] == self.index[&v] {
                let mut component = BTreeSet::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(&w);
                    component.insert(w);
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    self.components.push(component);
                }
            }
        }
    }
    let mut tarjan = Tarjan {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        components: Vec::new(),
    };
    for &v in graph.keys() {
        if !tarjan.index.contains_key(&v) {
            tarjan.visit(v);
        }
    }
    tarjan.components
}

/// The problem for one cycle: a shortest path through the component from
/// its first file (by path) back to it, and the component's other files. A
/// path of code outside test modules is shown if there is one (from the first
/// file on such a path), so that `(test)` on a step means the cycle needs it.
fn describe(krate: &str, tree: &Tree, graph: &Graph, component: &BTreeSet<usize>) -> String {
    let name = |f: usize| tree.files[f].0;
    let mut by_name: Vec<usize> = component.iter().copied().collect();
    by_name.sort_by_key(|f| name(*f));
    let path = by_name
        .iter()
        .find_map(|&start| shortest_cycle(graph, component, start, false))
        .or_else(|| shortest_cycle(graph, component, by_name[0], true))
        .expect("a strongly connected component has a cycle through each of its files");
    let start = path[0];
    let steps: Vec<String> = path
        .windows(2)
        .map(|w| {
            let seen = graph[&w[0]][&w[1]];
            let test = if seen.test_only { " (test)" } else { "" };
            format!("{}:{}{test}", name(w[0]), seen.line)
        })
        .chain(std::iter::once(name(start).to_owned()))
        .collect();
    let mut off_path: Vec<&str> = component
        .iter()
        .filter(|f| !path.contains(f))
        .map(|f| name(*f))
        .collect();
    off_path.sort_unstable();
    let also = if off_path.is_empty() {
        String::new()
    } else {
        format!("; the cycle's other files: {}", off_path.join(", "))
    };
    format!(
        "{krate}: module import cycle of {} files: {}{also}",
        component.len(),
        steps.join(" -> ")
    )
}

/// The files of a shortest cycle through `start` inside `component`, from
/// `start` back to it (breadth first, in file order), through test-only
/// edges if `test` is set; `None` when there is none.
fn shortest_cycle(
    graph: &Graph,
    component: &BTreeSet<usize>,
    start: usize,
    test: bool,
) -> Option<Vec<usize>> {
    let mut came_from: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        let next = graph[&v]
            .iter()
            .filter(|(w, seen)| component.contains(w) && (test || !seen.test_only));
        for (&w, _) in next {
            if w == start {
                let mut path = vec![v];
                while let Some(&p) = came_from.get(path.last().expect("not empty")) {
                    path.push(p);
                }
                path.reverse();
                // The path closes back on `start`: `start, ..., v, start`.
                path.push(start);
                return Some(path);
            }
            if let Entry::Vacant(e) = came_from.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crate of `(path under src/, text)` files.
    fn sources(files: &[(&str, &str)]) -> Sources {
        files
            .iter()
            .map(|(p, t)| ((*p).to_owned(), (*t).to_owned()))
            .collect()
    }

    /// A crate in three layers: `math`, `mesh` on it, `model` (with a child
    /// `model/grid.rs`) on both; a facade root; test modules that import
    /// their parents and what lies below.
    fn layered() -> Vec<(&'static str, &'static str)> {
        vec![
            (
                "lib.rs",
                "//! Uses crate::model::Model in prose.\n\
                 pub mod math;\npub mod mesh;\npub mod model;\n\
                 pub use model::Model;\n\
                 pub(crate) use mesh::{Mesh, MeshError as Error};\n",
            ),
            (
                "math.rs",
                "pub type Real = f64;\n\
                 #[cfg(test)]\nmod tests {\n    use super::*;\n    use crate::math::Real as R;\n}\n",
            ),
            (
                "mesh.rs",
                "use crate::math::Real;\npub struct Mesh(Vec<Real>);\npub struct MeshError;\n\
                 fn f() -> &'static str { \"crate::model::Model\" }\n",
            ),
            (
                "model.rs",
                "mod grid;\n\
                 use crate::{math::Real, mesh::{Mesh, MeshError}};\n\
                 pub struct Model { grid: grid::Grid }\n\
                 #[cfg(test)]\nmod tests {\n    use super::*;\n    use super::grid::Grid;\n}\n",
            ),
            (
                "model/grid.rs",
                "use super::super::math::Real;\npub struct Grid(Real);\n",
            ),
        ]
    }

    /// `files` with `line` added at the end of the file `path`.
    fn with_line(files: &[(&'static str, &'static str)], path: &str, line: &str) -> Sources {
        let mut s = sources(files);
        s.get_mut(path).expect("the file").push_str(line);
        s
    }

    #[test]
    fn a_layered_crate_has_no_cycle() {
        assert_eq!(
            cycles("layered", &sources(&layered())),
            Vec::<String>::new()
        );
    }

    #[test]
    fn a_two_file_cycle_is_caught_and_named() {
        let s = with_line(&layered(), "math.rs", "fn g(m: &crate::mesh::Mesh) {}\n");
        assert_eq!(
            cycles("layered", &s),
            ["layered: module import cycle of 2 files: math.rs:7 -> mesh.rs:1 -> math.rs"]
        );
    }

    #[test]
    fn a_three_file_cycle_through_a_brace_group_is_caught() {
        // math -> model/grid.rs (inside the group) -> math; and model sits
        // between them through its child `grid`.
        let s = with_line(
            &layered(),
            "math.rs",
            "use crate::{mesh::Mesh as _, model::{grid::Grid, self}};\n",
        );
        assert_eq!(
            cycles("layered", &s),
            [
                "layered: module import cycle of 4 files: math.rs:7 -> mesh.rs:1 -> math.rs; \
              the cycle's other files: model.rs, model/grid.rs"
            ]
        );
        let s = with_line(&layered(), "math.rs", "use crate::{model::{grid::Grid}};\n");
        assert_eq!(
            cycles("layered", &s),
            ["layered: module import cycle of 2 files: math.rs:7 -> model/grid.rs:1 -> math.rs"]
        );
        // Three files in one ring, `a -> b -> c -> a`, each through a group.
        let ring = sources(&[
            ("lib.rs", "mod a;\nmod b;\nmod c;\n"),
            ("a.rs", "use crate::{b::{B}};\npub struct A;\n"),
            ("b.rs", "use crate::{c::C, a as _};\npub struct B;\n"),
            ("c.rs", "pub struct C;\nfn f() { let _ = crate::a::A; }\n"),
        ]);
        assert_eq!(
            cycles("ring", &ring),
            [
                "ring: module import cycle of 3 files: a.rs:1 -> b.rs:1 -> a.rs; \
              the cycle's other files: c.rs"
            ]
        );
        let ring = sources(&[
            ("lib.rs", "mod a;\nmod b;\nmod c;\n"),
            ("a.rs", "use crate::{b::{B}};\npub struct A;\n"),
            ("b.rs", "use crate::{c::C};\npub struct B;\n"),
            ("c.rs", "pub struct C;\nfn f() { let _ = crate::a::A; }\n"),
        ]);
        assert_eq!(
            cycles("ring", &ring),
            ["ring: module import cycle of 3 files: a.rs:1 -> b.rs:1 -> c.rs:2 -> a.rs"]
        );
    }

    #[test]
    fn a_test_module_importing_its_parent_is_no_cycle() {
        let s = sources(&[
            ("lib.rs", "mod a;\nmod b;\n"),
            (
                "a.rs",
                "use crate::b::B;\npub struct A;\n\
                 #[cfg(test)]\nmod tests {\n    use super::*;\n    use crate::a::A as Same;\n    \
                 fn f() { super::A; }\n}\n",
            ),
            ("b.rs", "pub struct B;\n"),
        ]);
        assert!(cycles("t", &s).is_empty());
        // A test module's other imports are its file's: a cycle through one
        // is a cycle, marked as being in test code only.
        let s = with_line(
            &[
                ("lib.rs", "mod a;\nmod b;\n"),
                ("a.rs", "use crate::b::B;\n"),
                ("b.rs", "pub struct B;\n"),
            ],
            "b.rs",
            "#[cfg(test)]\nmod tests {\n    use super::*;\n    use crate::a;\n}\n",
        );
        assert_eq!(
            cycles("t", &s),
            ["t: module import cycle of 2 files: a.rs:1 -> b.rs:5 (test) -> a.rs"]
        );
    }

    /// The cycle shown is one of code outside test modules when there is one,
    /// even a longer one.
    #[test]
    fn the_cycle_shown_needs_no_test_code_if_it_can() {
        let s = sources(&[
            ("lib.rs", "mod a;\nmod b;\nmod c;\n"),
            ("a.rs", "use crate::b::B;\n"),
            (
                "b.rs",
                "use crate::c::C;\npub struct B;\n#[cfg(test)]\nmod tests {\n    use crate::a;\n}\n",
            ),
            ("c.rs", "pub struct C;\nfn f() { crate::a::g(); }\n"),
        ]);
        assert_eq!(
            cycles("t", &s),
            ["t: module import cycle of 3 files: a.rs:1 -> b.rs:1 -> c.rs:2 -> a.rs"]
        );
    }

    /// The rule: a parent's re-exports of its children are no edge, and a
    /// path through a re-export reaches the file the item is in. So a child
    /// naming its own item through the facade (`crate::X`) names itself
    /// (no cycle), while a sibling naming it names the child, which closes a
    /// cycle when the child names the sibling.
    #[test]
    fn a_facade_reexport_is_no_edge_and_is_seen_through() {
        let files = [
            (
                "lib.rs",
                "mod a;\nmod b;\npub use a::X;\npub(crate) use b::Y;\n",
            ),
            ("a.rs", "use crate::X as Own;\npub struct X;\n"),
            ("b.rs", "pub struct Y;\n"),
        ];
        assert!(cycles("f", &sources(&files)).is_empty());
        let s = with_line(&files, "b.rs", "fn f(_: crate::X) {}\n");
        assert!(cycles("f", &s).is_empty(), "b -> a only");
        let s = with_line(&files, "a.rs", "use crate::Y;\n");
        let s = {
            let mut s = s;
            s.get_mut("b.rs")
                .expect("b")
                .push_str("fn f(_: crate::X) {}\n");
            s
        };
        assert_eq!(
            cycles("f", &s),
            ["f: module import cycle of 2 files: a.rs:3 -> b.rs:2 -> a.rs"]
        );
    }

    /// A parent naming a child's item other than by a re-export depends on
    /// it: with the child naming the parent, that is a cycle.
    #[test]
    fn a_parent_using_its_child_is_an_edge() {
        let files = [
            ("lib.rs", "mod report;\n"),
            (
                "report.rs",
                "mod record;\npub use record::Record;\npub struct Table;\n",
            ),
            (
                "report/record.rs",
                "use super::Table;\npub struct Record;\n",
            ),
        ];
        assert!(cycles("r", &sources(&files)).is_empty());
        for line in [
            "fn f() { record::helper(); }\n",
            "use record::Record as R;\n",
            "use self::record::helper;\n",
            "fn f() { crate::report::record::helper(); }\n",
        ] {
            assert_eq!(
                cycles("r", &with_line(&files, "report.rs", line)),
                [
                    "r: module import cycle of 2 files: report.rs:4 -> report/record.rs:1 -> report.rs"
                ],
                "{line}"
            );
        }
    }

    #[test]
    fn modules_imported_by_name_and_inline_modules_resolve() {
        let files = [
            ("lib.rs", "mod a;\nmod b;\npub mod c { pub mod d; }\n"),
            ("a.rs", "use crate::b;\nfn f() { b::inner::g(); }\n"),
            ("b.rs", "pub mod inner;\n"),
            ("b/inner.rs", "pub fn g() {}\n"),
            ("c/d.rs", "pub fn h() {}\n"),
        ];
        assert!(cycles("m", &sources(&files)).is_empty());
        assert_eq!(
            cycles("m", &with_line(&files, "b/inner.rs", "use crate::a;\n")),
            ["m: module import cycle of 2 files: a.rs:2 -> b/inner.rs:2 -> a.rs"]
        );
        assert_eq!(
            cycles(
                "m",
                &with_line(&files, "c/d.rs", "fn k() { crate::a::f(); }\n")
            ),
            Vec::<String>::new(),
            "a does not name c::d"
        );
        assert_eq!(
            cycles("m", &with_line(&files, "a.rs", "use crate::c::d::h;\n")),
            Vec::<String>::new()
        );
        let s = with_line(&files, "a.rs", "use crate::c::d::h;\n");
        let mut s = s;
        s.get_mut("c/d.rs")
            .expect("d")
            .push_str("use crate::a::f;\n");
        assert_eq!(
            cycles("m", &s),
            ["m: module import cycle of 2 files: a.rs:3 -> c/d.rs:2 -> a.rs"]
        );
    }

    #[test]
    fn a_library_and_a_binary_are_crates_of_their_own() {
        // `main.rs` uses the library by its crate name; its `crate` is itself.
        let files = [
            ("lib.rs", "pub mod a;\nuse crate::a::f;\n"),
            ("a.rs", "pub fn f() { crate::g() }\n"),
            ("main.rs", "mod cli;\nfn main() { cli::run() }\n"),
            ("cli.rs", "pub fn run() { lib::a::f(); crate::main(); }\n"),
        ];
        assert_eq!(
            cycles("two", &sources(&files)),
            [
                "two: module import cycle of 2 files: a.rs:1 -> lib.rs:2 -> a.rs",
                "two: module import cycle of 2 files: cli.rs:1 -> main.rs:2 -> cli.rs",
            ]
        );
    }

    /// The injected-cycle test on a real crate: `palpate_geometry`'s sources
    /// as they are, then with one `use` added to its lowest module, `math`,
    /// naming a module built on it.
    #[test]
    fn injected_cycle_in_the_real_workspace_is_caught() {
        // The workspace root from here, not through `crate::project_root`:
        // naming the crate root from this module would close a cycle.
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/palpate_geometry/src");
        let mut sources = read(&src).expect("palpate_geometry's sources");
        assert!(sources.contains_key("math.rs") && sources.contains_key("point_cloud.rs"));
        let before = cycles("palpate_geometry", &sources);
        assert!(
            !before.iter().any(|p| p.contains("math.rs")),
            "math names no module above it: {before:?}"
        );

        // The line of point_cloud.rs naming math, the cycle's way back.
        let back = 1 + sources["point_cloud.rs"]
            .lines()
            .position(|l| l.starts_with("use crate::math"))
            .expect("point_cloud uses math");
        let math = sources.get_mut("math.rs").expect("math.rs");
        math.push_str("\n#[allow(unused_imports)]\nuse crate::point_cloud::PointCloud;\n");
        let line = math.lines().count();
        let after = cycles("palpate_geometry", &sources);
        let injected: Vec<&String> = after.iter().filter(|p| !before.contains(p)).collect();
        assert_eq!(
            injected,
            [&format!(
                "palpate_geometry: module import cycle of 2 files: math.rs:{line} -> \
                 point_cloud.rs:{back} -> math.rs"
            )],
            "{after:?}"
        );
    }
}
