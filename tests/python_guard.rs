//! Source check: every pyo3 entry point in `src/python/*.rs` (each `fn` of a `#[pymethods]`
//! block, each `#[pyfunction]` and the `#[pymodule]`) has a body that is one `guard(|| ...)`
//! call, so no Rust panic can reach Python as a `PanicException` (issue 8). The dynamic
//! counterpart, calling every `_core` callable with a panic injected, is
//! `tests/python/test_guard.py`.

use std::path::Path;

/// The source with comments, string and char literals blanked out (same byte offsets), so
/// brackets and keywords can be matched on plain text.
fn mask(src: &str) -> Vec<u8> {
    let s = src.as_bytes();
    let mut out = s.to_vec();
    let blank = |out: &mut Vec<u8>, a: usize, b: usize| {
        for c in &mut out[a..b] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let mut i = 0;
    while i < s.len() {
        let rest = &s[i..];
        let ident_before = i > 0 && (s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_');
        if rest.starts_with(b"//") {
            let j = rest
                .iter()
                .position(|&c| c == b'\n')
                .map_or(s.len(), |k| i + k);
            blank(&mut out, i, j);
            i = j;
        } else if rest.starts_with(b"/*") {
            let j = find(s, b"*/", i).map_or(s.len(), |k| k + 2);
            blank(&mut out, i, j);
            i = j;
        } else if rest[0] == b'r' && !ident_before && raw_hashes(rest).is_some() {
            let h = raw_hashes(rest).unwrap_or(0);
            let mut end = vec![b'"'];
            end.extend(std::iter::repeat(b'#').take(h));
            let j = find(s, &end, i + 2 + h).map_or(s.len(), |k| k + end.len());
            blank(&mut out, i, j);
            i = j;
        } else if rest[0] == b'"' {
            let mut j = i + 1;
            while j < s.len() && s[j] != b'"' {
                j += if s[j] == b'\\' { 2 } else { 1 };
            }
            blank(&mut out, i, (j + 1).min(s.len()));
            i = j + 1;
        } else if rest[0] == b'\'' {
            // a char literal ('x', '\n', '\u{..}') or a lifetime ('py)
            let len = if rest.get(1) == Some(&b'\\') {
                rest[2..].iter().position(|&c| c == b'\'').map(|k| k + 3)
            } else if rest.get(2) == Some(&b'\'') {
                Some(3)
            } else {
                None
            };
            match len {
                Some(l) => {
                    blank(&mut out, i, i + l);
                    i += l;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    out
}

/// `r"`, `r#"`, ...: the number of hashes of a raw string opening at `rest`.
fn raw_hashes(rest: &[u8]) -> Option<usize> {
    let h = rest[1..].iter().take_while(|&&c| c == b'#').count();
    (rest.get(1 + h) == Some(&b'"')).then_some(h)
}

fn find(s: &[u8], pat: &[u8], from: usize) -> Option<usize> {
    (from..s.len().saturating_sub(pat.len() - 1)).find(|&k| s[k..].starts_with(pat))
}

/// Index of the bracket closing the one at `open`.
fn close(m: &[u8], open: usize) -> usize {
    let (o, c) = (m[open], if m[open] == b'(' { b')' } else { b'}' });
    let mut depth = 0;
    for (k, &ch) in m.iter().enumerate().skip(open) {
        if ch == o {
            depth += 1;
        } else if ch == c {
            depth -= 1;
            if depth == 0 {
                return k;
            }
        }
    }
    panic!("unbalanced bracket at byte {open}")
}

/// The next `fn` keyword (as a whole word) in `m[from..to]`.
fn next_fn(m: &[u8], from: usize, to: usize) -> Option<usize> {
    (from..to.saturating_sub(3)).find(|&k| {
        m[k..].starts_with(b"fn ")
            && (k == 0 || !(m[k - 1].is_ascii_alphanumeric() || m[k - 1] == b'_'))
    })
}

/// (name, body start, body end) of a function whose `fn` keyword is at `at`.
fn function(m: &[u8], src: &str, at: usize) -> (String, usize, usize) {
    let name: String = src[at + 3..]
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    let params = find(m, b"(", at).expect("fn without parameters");
    let body = find(m, b"{", close(m, params)).expect("fn without body");
    (name, body, close(m, body))
}

/// Every entry point of one file: (name, body start, body end).
fn entry_points(src: &str) -> Vec<(String, usize, usize)> {
    let m = mask(src);
    let mut out = Vec::new();
    let mut k = 0;
    // `#[pyo3::pymethods]`: the blocks `robot_methods!` (src/python/declare.rs) generates, so the
    // macro's own arms are checked here; the declarations they expand are counted below
    while let Some(a) = [&b"#[pymethods]"[..], b"#[pyo3::pymethods]"]
        .iter()
        .filter_map(|pat| find(&m, pat, k))
        .min()
    {
        let open = find(
            &m,
            b"{",
            find(&m, b"impl", a).expect("pymethods without impl"),
        )
        .expect("impl without body");
        let end = close(&m, open);
        let mut f = open;
        while let Some(at) = next_fn(&m, f, end) {
            let e = function(&m, src, at);
            f = e.2;
            out.push(e);
        }
        k = end;
    }
    for attr in [&b"#[pyfunction]"[..], b"#[pymodule]"] {
        let mut k = 0;
        while let Some(a) = find(&m, attr, k) {
            let at = next_fn(&m, a, m.len()).expect("attribute without fn");
            out.push(function(&m, src, at));
            k = at;
        }
    }
    out
}

/// Methods declared in `robot_methods! { ... }` blocks (each `array fn`, `scalar fn` or
/// `stub "...";` declaration) and property getters and setters declared in `getters! { ... }`
/// blocks: guarded by construction, since every arm of the macros wraps the body in `guard`
/// (checked as entry points of src/python/declare.rs).
fn declared(src: &str) -> usize {
    let m = mask(src);
    let mut n = 0;
    let mut k = 0;
    while let Some(a) = find(&m, b"robot_methods! {", k) {
        let open = a + "robot_methods! ".len();
        let end = close(&m, open);
        let body = String::from_utf8_lossy(&m[open..end]).to_string();
        n += body.matches("array fn ").count() + body.matches("scalar fn ").count();
        // `stub "...";`: the string is blanked by `mask`, the keyword is not
        n += body.split_whitespace().filter(|w| *w == "stub").count();
        k = end;
    }
    // `getters! { ...; name: T as "py type" = |s| value; set fn f(v: U as "py") = |s| ...; }`:
    // one getter or setter per `= |`
    let mut k = 0;
    while let Some(a) = find(&m, b"getters! {", k) {
        let open = a + "getters! ".len();
        let end = close(&m, open);
        n += String::from_utf8_lossy(&m[open..end])
            .matches("= |")
            .count();
        k = end;
    }
    n
}

fn unguarded(src: &str) -> Vec<String> {
    let m = mask(src);
    entry_points(src)
        .into_iter()
        .filter(|(_, a, b)| {
            !String::from_utf8_lossy(&m[a + 1..*b])
                .trim_start()
                .starts_with("guard(||")
        })
        .map(|(name, _, _)| name)
        .collect()
}

#[test]
fn every_python_entry_point_runs_inside_guard() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/python");
    // every .rs file under src/python, subfolders included (src/python/lagrangian/)
    let (mut files, mut dirs) = (Vec::new(), vec![dir.clone()]);
    while let Some(d) = dirs.pop() {
        for p in std::fs::read_dir(&d)
            .expect("src/python")
            .map(|e| e.expect("dir entry").path())
        {
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    files.sort();
    let (mut checked, mut bad) = (0, Vec::new());
    for p in &files {
        let src = std::fs::read_to_string(p).expect("readable source");
        checked += entry_points(&src).len() + declared(&src);
        for name in unguarded(&src) {
            bad.push(format!("{}: fn {name}", p.display()));
        }
    }
    assert!(
        bad.is_empty(),
        "entry points whose body is not `guard(|| ...)`:\n{}",
        bad.join("\n")
    );
    // the bindings have well over 150 entry points; far fewer means the scan is broken
    assert!(checked > 150, "only {checked} entry points found");
}

#[test]
fn the_scan_sees_through_strings_comments_and_lifetimes() {
    let src = r##"
#[pymethods]
impl X {
    /// doc with a brace { and fn inside
    fn a<'py>(&self, py: Python<'py>) -> PyResult<()> {
        guard(|| { let c = '{'; let s = "}"; Ok(()) })
    }
    fn b(&self) -> PyResult<u8> {
        let s = r#"guard(|| "#; // guard(
        guard(|| Ok(1))
    }
}
#[pyfunction]
#[pyo3(signature = (x=1))]
fn c(x: u8) -> PyResult<u8> { Ok(x) }
fn not_an_entry_point() {}
"##;
    let names: Vec<String> = entry_points(src).into_iter().map(|e| e.0).collect();
    assert_eq!(names, ["a", "b", "c"]);
    assert_eq!(unguarded(src), ["b", "c"]);
}

#[test]
fn declarations_are_counted_and_the_macro_is_scanned() {
    let src = r##"
robot_methods! {
    section "x";
    /// doc: array fn in a comment does not count
    array fn a(q) -> |n| [n];
    kernel |m, d, ins, out| { Ok(()) }
    /// doc
    scalar fn b(q);
    kernel |m, d, ins| 1.0;
    /// doc
    stub "(self) -> int";
    fn c(&self) -> PyResult<usize> { Ok(1) }
    array fn d = batch::Crba;
    scalar fn e = batch::KineticEnergy;
}
getters! {
    const S; class P as "P"; section "x:P";
    /// doc: = | in a comment does not count
    f: bool as "bool" = |s| s.f;
    g<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| convert::array(py, &[1], vec![s.g]);
    h: f64 as "float" = |s| s.h;
    set fn set_h(v: f64 as "float") = |s| s.update(v);
}
"##;
    // five methods, three getters and one setter
    assert_eq!(declared(src), 9);
    let declare = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("src/python/declare.rs"),
    )
    .expect("declare.rs");
    // `robot_methods!`'s five method arms (array / scalar with an inline kernel or a `batch::`
    // row operation, stub) and `getters!`'s three helper arms (getter, getter with the GIL
    // token, setter) each generate a method; all eight bodies are one `guard` call
    assert_eq!(entry_points(&declare).len(), 8);
    assert!(unguarded(&declare).is_empty());
}
