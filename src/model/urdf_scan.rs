//! A scan of URDF text for numbers that do not read as numbers, naming where they are.
//!
//! urdf-rs reports a bad number as "custom: invalid float literal", without the element, the
//! attribute or the text, and it silently drops the tokens of a vector it cannot read
//! (`xyz="1 x 2 3"` reads as `[1, 2, 3]`). This scan runs before urdf-rs and checks every
//! numeric attribute the URDF format defines, in the elements where it defines them, with the
//! same reading urdf-rs uses (`str::parse::<f64>` of the trimmed text, vectors split on
//! whitespace): `link 'forearm': <inertial><mass value="np.float64(3.7)">: not a number
//! (line 12)`. Elements the format does not define (`<gazebo>`, `<transmission>`, ...) are not
//! looked into.
//!
//! Also here: [`expand_entities`], which reads a document type declaration's internal subset
//! (`<!DOCTYPE robot [ <!ENTITY l "0.5"> ]>`, which neither XML parser urdf-rs uses accepts)
//! and expands its general entities, bounded. What does not live here: the XML
//! well-formedness check and the conversion (urdf-rs and `urdf.rs`).

use crate::error::{Error, Result};
use std::borrow::Cow;

/// The numeric attributes of a URDF element (by its name and its parent's name) and how many
/// numbers each holds; `None` for elements with none.
fn numeric_attributes(parent: &str, element: &str) -> Option<&'static [(&'static str, usize)]> {
    Some(match (parent, element) {
        ("inertial", "mass") => &[("value", 1)],
        ("inertial", "inertia") => &[
            ("ixx", 1),
            ("ixy", 1),
            ("ixz", 1),
            ("iyy", 1),
            ("iyz", 1),
            ("izz", 1),
        ],
        ("inertial" | "visual" | "collision" | "joint", "origin") => &[("xyz", 3), ("rpy", 3)],
        ("joint", "axis") => &[("xyz", 3)],
        ("joint", "limit") => &[("lower", 1), ("upper", 1), ("effort", 1), ("velocity", 1)],
        ("joint", "mimic") => &[("multiplier", 1), ("offset", 1)],
        ("joint", "dynamics") => &[("damping", 1), ("friction", 1)],
        ("joint", "calibration") => &[("rising", 1), ("falling", 1)],
        ("joint", "safety_controller") => &[
            ("soft_lower_limit", 1),
            ("soft_upper_limit", 1),
            ("k_position", 1),
            ("k_velocity", 1),
        ],
        ("geometry", "box") => &[("size", 3)],
        ("geometry", "cylinder" | "capsule") => &[("radius", 1), ("length", 1)],
        ("geometry", "sphere") => &[("radius", 1)],
        ("geometry", "mesh") => &[("scale", 3)],
        ("material", "color") => &[("rgba", 4)],
        _ => return None,
    })
}

/// The attributes urdf-rs requires on an element (a missing one is reported by urdf-rs as
/// "missing field `filename`", without the element).
fn required_attributes(parent: &str, element: &str) -> &'static [&'static str] {
    match (parent, element) {
        ("robot", "link" | "material") => &["name"],
        ("robot", "joint") => &["name", "type"],
        ("joint", "parent" | "child") => &["link"],
        ("joint", "mimic") => &["joint"],
        ("material", "texture") | ("geometry", "mesh") => &["filename"],
        _ => &[],
    }
}

/// Elements whose content the URDF format defines (the scan descends only through these).
fn is_urdf_container(parent: &str, element: &str) -> bool {
    matches!(
        (parent, element),
        ("", "robot")
            | ("robot", "link" | "joint" | "material")
            | ("link", "inertial" | "visual" | "collision")
            | ("visual" | "collision", "geometry")
            | ("visual", "material")
    )
}

/// One opening tag: its name, attributes (name, decoded value) and whether it closes itself.
struct Tag<'a> {
    name: &'a str,
    attributes: Vec<(&'a str, String)>,
    empty: bool,
}

fn decode(raw: &str) -> String {
    if !raw.contains('&') {
        return raw.to_string();
    }
    let mut out = String::with_capacity(raw.len());
    let mut rest = raw;
    while let Some(k) = rest.find('&') {
        out.push_str(&rest[..k]);
        rest = &rest[k..];
        let Some(end) = rest.find(';') else { break };
        let entity = &rest[1..end];
        let c = match entity {
            "lt" => Some('<'),
            "gt" => Some('>'),
            "amp" => Some('&'),
            "quot" => Some('"'),
            "apos" => Some('\''),
            e if e.starts_with("#x") => u32::from_str_radix(&e[2..], 16)
                .ok()
                .and_then(char::from_u32),
            e if e.starts_with('#') => e[1..].parse().ok().and_then(char::from_u32),
            _ => None,
        };
        match c {
            Some(c) => out.push(c),
            None => out.push_str(&rest[..=end]),
        }
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    out
}

fn parse_tag(body: &str) -> Tag<'_> {
    let empty = body.ends_with('/');
    let body = body.strip_suffix('/').unwrap_or(body);
    let name_end = body.find(|c: char| c.is_whitespace()).unwrap_or(body.len());
    let name = &body[..name_end];
    let mut attributes = Vec::new();
    let mut rest = &body[name_end..];
    while let Some(eq) = rest.find('=') {
        let key = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let Some(close) = after[1..].find(q) else {
            break;
        };
        attributes.push((key, decode(&after[1..1 + close])));
        rest = &after[close + 2..];
    }
    Tag {
        name,
        attributes,
        empty,
    }
}

/// Why `text` does not read as `count` numbers (as urdf-rs reads them), if it does not.
fn number_problem(text: &str, count: usize) -> Option<String> {
    if count == 1 {
        return match text.trim().parse::<f64>() {
            Ok(_) => None,
            Err(_) => Some("not a number".into()),
        };
    }
    let tokens: Vec<&str> = text.split_whitespace().collect();
    if let Some(bad) = tokens.iter().find(|t| t.parse::<f64>().is_err()) {
        return Some(format!("\"{bad}\" is not a number"));
    }
    if tokens.len() != count {
        return Some(format!(
            "expected {count} numbers separated by spaces, found {}",
            tokens.len()
        ));
    }
    None
}

/// The index of the `>` that ends the tag whose body starts at `from` (quoted attribute values
/// skipped), or `b.len()` for an unterminated tag. Shared with the nesting guard in `urdf.rs`.
pub(crate) fn tag_end(b: &[u8], from: usize) -> usize {
    let mut j = from;
    let mut quote = 0u8;
    while j < b.len() {
        let c = b[j];
        if quote != 0 {
            if c == quote {
                quote = 0;
            }
        } else if c == b'"' || c == b'\'' {
            quote = c;
        } else if c == b'>' {
            break;
        }
        j += 1;
    }
    j
}

/// Refuse the first numeric attribute that does not read as numbers, naming the link or joint
/// (by name), the element path below it, the attribute, the text and the line.
pub(crate) fn check(xml: &str) -> Result<()> {
    let b = xml.as_bytes();
    let find = |from: usize, pat: &str| xml.get(from..).and_then(|r| r.find(pat)).map(|p| from + p);
    // Open elements: (name, whether the scan looks inside it).
    let mut stack: Vec<(&str, bool)> = Vec::new();
    // The named owner of the current element (link 'x', joint 'y', material 'z').
    let mut owner: Vec<(usize, String)> = Vec::new();
    // How many links, joints and materials came so far (to name one without a name).
    let mut seen: std::collections::BTreeMap<&str, usize> = Default::default();
    let mut i = 0usize;
    while let Some(lt) = find(i, "<") {
        let rest = &xml[lt + 1..];
        if rest.starts_with("!--") {
            i = find(lt + 4, "-->").map_or(b.len(), |p| p + 3);
            continue;
        }
        if rest.starts_with("![CDATA[") {
            i = find(lt + 9, "]]>").map_or(b.len(), |p| p + 3);
            continue;
        }
        if rest.starts_with('?') || rest.starts_with('!') {
            i = find(lt + 1, ">").map_or(b.len(), |p| p + 1);
            continue;
        }
        let j = tag_end(b, lt + 1);
        if j >= b.len() {
            return Ok(()); // unterminated: urdf-rs will say so
        }
        let body = xml[lt + 1..j].trim();
        i = j + 1;
        if let Some(closing) = body.strip_prefix('/') {
            let name = closing.trim();
            if let Some(k) = stack.iter().rposition(|(n, _)| *n == name) {
                stack.truncate(k);
                owner.retain(|(depth, _)| *depth < k);
            }
            continue;
        }
        let tag = parse_tag(body);
        let (parent, inside) = stack.last().copied().unwrap_or(("", true));
        if !inside {
            if !tag.empty {
                stack.push((tag.name, false));
            }
            continue;
        }
        let attr = |key: &str| {
            tag.attributes
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, v)| v.as_str())
        };
        if matches!(tag.name, "link" | "joint" | "material") {
            let count = seen.entry(tag.name).or_insert(0usize);
            *count += 1;
            let label = match attr("name") {
                Some(n) => format!("{} '{n}'", tag.name),
                None => format!("{} #{count}", tag.name),
            };
            owner.push((stack.len(), label));
        }
        let locate = |stack: &[(&str, bool)], owner: &[(usize, String)]| {
            let line = xml[..lt].matches('\n').count() + 1;
            let depth = owner.last().map_or(0, |(d, _)| *d + 1);
            let path: String = stack[depth.min(stack.len())..]
                .iter()
                .map(|(n, _)| format!("<{n}>"))
                .collect();
            let element = owner
                .last()
                .map_or_else(|| "document".to_string(), |(_, l)| l.clone());
            (element, path, line)
        };
        if let Some(key) = required_attributes(parent, tag.name)
            .iter()
            .find(|k| attr(k).is_none())
        {
            let (element, path, line) = locate(&stack, &owner);
            return Err(Error::Urdf {
                element,
                message: format!(
                    "{path}<{}>: the required attribute '{key}' is missing (line {line})",
                    tag.name
                ),
            });
        }
        if let Some(attrs) = numeric_attributes(parent, tag.name) {
            for (key, count) in attrs {
                let Some(text) = attr(key) else { continue };
                if let Some(problem) = number_problem(text, *count) {
                    let (element, path, line) = locate(&stack, &owner);
                    return Err(Error::Urdf {
                        element,
                        message: format!(
                            "{path}<{} {key}=\"{text}\">: {problem} (line {line})",
                            tag.name
                        ),
                    });
                }
            }
        }
        if !tag.empty {
            let looks_inside = is_urdf_container(parent, tag.name);
            stack.push((tag.name, looks_inside));
        } else if matches!(tag.name, "link" | "joint" | "material") {
            owner.pop();
        }
    }
    Ok(())
}

/// Bytes that entity references may add to a document at least (1 MiB) ...
const ENTITY_BUDGET_FLOOR: usize = 1 << 20;
/// ... and per byte of the document: an expansion beyond `max(floor, 8 x document)` is an
/// entity bomb ("billion laughs": ten entities each referring ten times to the previous one
/// turn 1 KB into 3 GB), refused before it is built.
const ENTITY_AMPLIFICATION: usize = 8;
/// Deepest chain of entities referring to entities.
const ENTITY_DEPTH: usize = 64;

fn dtd_err(message: impl Into<String>) -> Error {
    Error::Urdf {
        element: "document".into(),
        message: format!("<!DOCTYPE>: {}", message.into()),
    }
}

/// The document with its document type declaration blanked out (its newlines kept, so lines
/// keep their numbers) and the general entities its internal subset declares expanded in
/// element content and attribute values; borrowed unchanged when it has no `<!DOCTYPE`.
///
/// Supported: `<!ENTITY name "value">` (values may refer to other entities; the first
/// declaration of a name binds, as in XML), comments, processing instructions, and `<!ELEMENT>`,
/// `<!NOTATION>` and `<!ATTLIST>` without default values, which change nothing here. An external
/// subset (`SYSTEM "robot.dtd"`) is never read. Refused with an error naming the construct:
/// external entities (`SYSTEM`/`PUBLIC`, never fetched), parameter entities (`%`), attribute
/// defaults, references to undeclared or recursive entities, and expansions beyond
/// `max(1 MiB, 8 x the document)` bytes (entity bombs), which are refused while expanding, so
/// time and memory stay proportional to that bound. Character references and the five
/// predefined entities are left for the parser.
pub(crate) fn expand_entities(xml: &str) -> Result<Cow<'_, str>> {
    let Some(start) = doctype_start(xml) else {
        return Ok(Cow::Borrowed(xml));
    };
    let dtd = parse_doctype(xml, start)?;
    let budget = xml
        .len()
        .saturating_mul(ENTITY_AMPLIFICATION)
        .max(ENTITY_BUDGET_FLOOR);
    let mut out = String::new();
    reserve(&mut out, xml.len())?;
    out.push_str(&xml[..start]);
    out.extend(xml[start..dtd.end].chars().filter(|c| *c == '\n'));
    Expander {
        dtd: &dtd,
        out,
        budget,
    }
    .run(&xml[dtd.end..])
    .map(Cow::Owned)
}

fn reserve(out: &mut String, more: usize) -> Result<()> {
    out.try_reserve(more).map_err(|_| Error::OutOfMemory {
        what: "URDF entity expansion".into(),
        bytes: out.len().saturating_add(more),
    })
}

/// Where `<!DOCTYPE` starts, if the prolog (BOM, XML declaration, comments, processing
/// instructions, white space) is followed by one.
fn doctype_start(xml: &str) -> Option<usize> {
    let mut i = if xml.starts_with('\u{feff}') { 3 } else { 0 };
    loop {
        let rest = &xml[i..];
        let trimmed = rest.trim_start_matches([' ', '\t', '\r', '\n']);
        i += rest.len() - trimmed.len();
        if trimmed.starts_with("<!DOCTYPE") {
            return Some(i);
        }
        let close = if trimmed.starts_with("<?") {
            "?>"
        } else if trimmed.starts_with("<!--") {
            "-->"
        } else {
            return None;
        };
        i += trimmed.find(close)? + close.len();
    }
}

/// What a document type declaration says: its general entities and external subset.
struct Doctype<'a> {
    /// (name, replacement text), in declaration order; the first of a name binds.
    entities: Vec<(&'a str, &'a str)>,
    /// Index in `entities` by name.
    by_name: std::collections::HashMap<&'a str, usize>,
    /// The external subset's system identifier (never read), for messages.
    external: Option<&'a str>,
    /// Byte just past the declaration's `>`.
    end: usize,
}

impl Doctype<'_> {
    fn entity(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }
}

/// A cursor over the declaration's text.
struct Cursor<'a> {
    s: &'a str,
    i: usize,
}

impl<'a> Cursor<'a> {
    fn rest(&self) -> &'a str {
        &self.s[self.i..]
    }
    /// Skip white space; whether there was any.
    fn space(&mut self) -> bool {
        let r = self.rest();
        let t = r.trim_start_matches([' ', '\t', '\r', '\n']);
        self.i += r.len() - t.len();
        t.len() < r.len()
    }
    fn eat(&mut self, p: &str) -> bool {
        let ok = self.rest().starts_with(p);
        if ok {
            self.i += p.len();
        }
        ok
    }
    fn name(&mut self) -> &'a str {
        let r = self.rest();
        let n = r
            .find(|c: char| c.is_whitespace() || matches!(c, '[' | ']' | '>' | '"' | '\'' | '%'))
            .unwrap_or(r.len());
        self.i += n;
        &r[..n]
    }
    fn quoted(&mut self, what: &str) -> Result<&'a str> {
        let r = self.rest();
        let q = match r.chars().next() {
            Some(q @ ('"' | '\'')) => q,
            _ => return Err(dtd_err(format!("{what}: expected a quoted value"))),
        };
        let end = r[1..]
            .find(q)
            .ok_or_else(|| dtd_err(format!("{what}: the quoted value is not closed")))?;
        self.i += end + 2;
        Ok(&r[1..=end])
    }
    /// Skip to just past this declaration's `>` (outside quotes); whether it held a quoted
    /// literal.
    fn skip_declaration(&mut self, what: &str) -> Result<bool> {
        let mut literal = false;
        loop {
            match self.rest().chars().next() {
                None => return Err(dtd_err(format!("{what} is not closed with '>'"))),
                Some('>') => {
                    self.i += 1;
                    return Ok(literal);
                }
                Some('"' | '\'') => {
                    self.quoted(what)?;
                    literal = true;
                }
                Some(c) => self.i += c.len_utf8(),
            }
        }
    }
    fn line(&self) -> usize {
        self.s[..self.i].matches('\n').count() + 1
    }
}

fn parse_doctype(xml: &str, start: usize) -> Result<Doctype<'_>> {
    let mut c = Cursor {
        s: xml,
        i: start + "<!DOCTYPE".len(),
    };
    if !c.space() || c.name().is_empty() {
        return Err(dtd_err("expected the root element's name after <!DOCTYPE"));
    }
    c.space();
    let mut external = None;
    if c.eat("SYSTEM") {
        c.space();
        external = Some(c.quoted("the external subset's SYSTEM identifier")?);
    } else if c.eat("PUBLIC") {
        c.space();
        c.quoted("the external subset's PUBLIC identifier")?;
        c.space();
        external = Some(c.quoted("the external subset's SYSTEM identifier")?);
    }
    c.space();
    let mut entities = Vec::new();
    let mut by_name = std::collections::HashMap::new();
    if c.eat("[") {
        loop {
            c.space();
            if c.eat("]") {
                break;
            }
            let at = c.line();
            if c.eat("<!--") {
                let end = c
                    .rest()
                    .find("-->")
                    .ok_or_else(|| dtd_err("a comment is not closed"))?;
                c.i += end + 3;
            } else if c.eat("<?") {
                let end = c
                    .rest()
                    .find("?>")
                    .ok_or_else(|| dtd_err("a processing instruction is not closed"))?;
                c.i += end + 2;
            } else if c.rest().starts_with('%') {
                return Err(dtd_err(format!(
                    "parameter entity references ('{}...') are not supported (line {at})",
                    c.rest().chars().take(16).collect::<String>()
                )));
            } else if c.eat("<!ENTITY") {
                c.space();
                if c.rest().starts_with('%') {
                    return Err(dtd_err(format!(
                        "parameter entities (<!ENTITY % ...>) are not supported (line {at})"
                    )));
                }
                let name = c.name();
                if name.is_empty() {
                    return Err(dtd_err(format!("<!ENTITY> without a name (line {at})")));
                }
                c.space();
                if c.rest().starts_with("SYSTEM") || c.rest().starts_with("PUBLIC") {
                    return Err(dtd_err(format!(
                        "entity '{name}' is external (SYSTEM/PUBLIC): external entities are never read (line {at})"
                    )));
                }
                let value = c.quoted(&format!("entity '{name}'"))?;
                if value.contains('%') {
                    return Err(dtd_err(format!(
                        "entity '{name}': parameter entity references (%) are not supported (line {at})"
                    )));
                }
                c.space();
                if !c.eat(">") {
                    return Err(dtd_err(format!(
                        "entity '{name}': expected '>' after its value (line {at})"
                    )));
                }
                by_name.entry(name).or_insert_with(|| {
                    entities.push((name, value));
                    entities.len() - 1
                });
            } else if c.eat("<!ATTLIST") {
                if c.skip_declaration("<!ATTLIST>")? {
                    return Err(dtd_err(format!(
                        "attribute defaults (<!ATTLIST ... \"value\">) are not supported: write the attribute on the element (line {at})"
                    )));
                }
            } else if c.eat("<!ELEMENT") || c.eat("<!NOTATION") {
                c.skip_declaration("a declaration")?;
            } else {
                return Err(dtd_err(format!(
                    "unexpected text in the internal subset: '{}' (line {at})",
                    c.rest().chars().take(16).collect::<String>()
                )));
            }
        }
        c.space();
    }
    if !c.eat(">") {
        return Err(dtd_err(format!(
            "expected '>' to close the declaration (line {})",
            c.line()
        )));
    }
    Ok(Doctype {
        entities,
        by_name,
        external,
        end: c.i,
    })
}

/// Where the expansion is in the markup.
#[derive(Clone, Copy, PartialEq)]
enum Place {
    Content,
    /// Inside a tag, outside attribute values.
    Tag,
    /// Inside an attribute value delimited by this quote, opened in the text at this depth of
    /// the frame stack (text from entities referenced inside it is data, quotes included).
    Value(u8, usize),
    /// Inside a comment, CDATA section or processing instruction, until this text.
    Skip(&'static str),
}

struct Expander<'d, 'a> {
    dtd: &'d Doctype<'a>,
    out: String,
    /// What entity references may still add (bytes, plus one per reference).
    budget: usize,
}

impl Expander<'_, '_> {
    fn emit(&mut self, s: &str, from_entity: bool) -> Result<()> {
        if from_entity {
            self.spend(s.len())?;
        }
        reserve(&mut self.out, s.len())?;
        self.out.push_str(s);
        Ok(())
    }

    fn spend(&mut self, n: usize) -> Result<()> {
        self.budget = self.budget.checked_sub(n).ok_or_else(|| {
            dtd_err(format!(
                "entity expansion exceeds its bound (max(1 MiB, {ENTITY_AMPLIFICATION} x the document)): refused as an entity bomb (\"billion laughs\")"
            ))
        })?;
        Ok(())
    }

    /// One pass over the document; entity replacement texts are read through a stack of
    /// frames (text, position, entity index), never by recursion.
    fn run(mut self, body: &str) -> Result<String> {
        let mut stack: Vec<(&str, usize, Option<usize>)> = vec![(body, 0, None)];
        let mut place = Place::Content;
        loop {
            let depth = stack.len();
            let Some(&mut (text, ref mut pos, entity)) = stack.last_mut() else {
                break;
            };
            let rest = &text[*pos..];
            if rest.is_empty() {
                stack.pop();
                continue;
            }
            let from_entity = entity.is_some();
            let b = rest.as_bytes();
            // the run up to the next byte that matters here, copied as is
            let stop = match place {
                Place::Skip(end) => {
                    let (n, next) = match rest.find(end) {
                        Some(k) => (k + end.len(), Place::Content),
                        None => (rest.len(), place),
                    };
                    *pos += n;
                    place = next;
                    self.emit(&rest[..n], from_entity)?;
                    continue;
                }
                Place::Content => b.iter().position(|c| matches!(c, b'<' | b'&')),
                Place::Tag => b.iter().position(|c| matches!(c, b'"' | b'\'' | b'>')),
                Place::Value(..) => b
                    .iter()
                    .position(|c| matches!(c, b'"' | b'\'' | b'&' | b'<')),
            };
            let k = stop.unwrap_or(b.len());
            *pos += k;
            self.emit(&rest[..k], from_entity)?;
            if k == b.len() {
                continue;
            }
            let rest = &rest[k..];
            match (place, b[k]) {
                (Place::Content, b'<') => {
                    let (open, next) = if rest.starts_with("<!--") {
                        ("<!--", Place::Skip("-->"))
                    } else if rest.starts_with("<![CDATA[") {
                        ("<![CDATA[", Place::Skip("]]>"))
                    } else if rest.starts_with("<?") {
                        ("<?", Place::Skip("?>"))
                    } else {
                        ("<", Place::Tag)
                    };
                    *pos += open.len();
                    place = next;
                    self.emit(open, from_entity)?;
                }
                (Place::Tag, q @ (b'"' | b'\'')) => {
                    *pos += 1;
                    place = Place::Value(q, depth);
                    self.emit(&rest[..1], from_entity)?;
                }
                (Place::Tag, _) => {
                    *pos += 1;
                    place = Place::Content;
                    self.emit(">", from_entity)?;
                }
                (Place::Value(q, opened), c @ (b'"' | b'\'')) => {
                    *pos += 1;
                    if depth > opened {
                        // a quote from an entity is data, not the value's end
                        self.emit(if c == b'"' { "&quot;" } else { "&apos;" }, true)?;
                    } else {
                        if c == q {
                            place = Place::Tag;
                        }
                        self.emit(&rest[..1], from_entity)?;
                    }
                }
                (Place::Value(_, opened), b'<') => {
                    if let (true, Some(e)) = (depth > opened, entity) {
                        return Err(dtd_err(format!(
                            "entity '{}' holds '<', which an attribute value cannot contain",
                            self.dtd.entities[e].0
                        )));
                    }
                    *pos += 1;
                    self.emit("<", from_entity)?;
                }
                (_, _) => {
                    // '&' in content or an attribute value: a reference
                    let name = rest[1..]
                        .find(|c: char| {
                            c.is_whitespace() || matches!(c, ';' | '&' | '<' | '>' | '"' | '\'')
                        })
                        .filter(|&e| rest[1 + e..].starts_with(';'))
                        .map(|e| &rest[1..=e]);
                    let known = |n: &str| {
                        n.starts_with('#') || matches!(n, "lt" | "gt" | "amp" | "quot" | "apos")
                    };
                    match name {
                        Some(n) if !known(n) => {
                            let Some(e) = self.dtd.entity(n) else {
                                let external = self.dtd.external.map_or(String::new(), |x| {
                                    format!(" (the external DTD '{x}' is never read)")
                                });
                                return Err(dtd_err(format!(
                                    "the entity '&{n};' is not declared{external}"
                                )));
                            };
                            if stack.iter().any(|f| f.2 == Some(e)) {
                                return Err(dtd_err(format!(
                                    "entity '{n}' refers to itself (a recursive entity)"
                                )));
                            }
                            if stack.len() > ENTITY_DEPTH {
                                return Err(dtd_err(format!(
                                    "entities refer to entities more than {ENTITY_DEPTH} deep"
                                )));
                            }
                            self.spend(1)?;
                            if let Some(top) = stack.last_mut() {
                                top.1 += n.len() + 2;
                            }
                            stack.push((self.dtd.entities[e].1, 0, Some(e)));
                        }
                        // character references, predefined entities and a bare '&': the parser's
                        _ => {
                            *pos += 1;
                            self.emit("&", from_entity)?;
                        }
                    }
                }
            }
        }
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::check;

    fn message(xml: &str) -> String {
        check(xml).unwrap_err().to_string()
    }

    #[test]
    fn names_link_element_attribute_text_and_line() {
        let xml = "<robot name='r'>\n<link name='forearm'>\n<inertial>\n<mass value=\"np.float64(3.7)\"/>\n</inertial></link></robot>";
        assert_eq!(
            message(xml),
            "URDF link 'forearm': <inertial><mass value=\"np.float64(3.7)\">: not a number (line 4)"
        );
    }

    #[test]
    fn vectors_with_a_bad_token_or_a_wrong_count() {
        let j = |xyz: &str| {
            format!("<robot name='r'><joint name='elbow' type='revolute'><axis xyz='{xyz}'/></joint></robot>")
        };
        assert!(message(&j("0 x 1"))
            .contains("joint 'elbow': <axis xyz=\"0 x 1\">: \"x\" is not a number"));
        assert!(message(&j("0 1")).contains("expected 3 numbers"));
        assert!(check(&j(" 0  0 1 ")).is_ok());
    }

    #[test]
    fn a_missing_required_attribute_is_named() {
        let xml = "<robot name='r'><link name='a'><visual><material name='m'>\n<texture/></material></visual></link></robot>";
        assert_eq!(
            message(xml),
            "URDF material 'm': <texture>: the required attribute 'filename' is missing (line 2)"
        );
    }

    #[test]
    fn foreign_elements_comments_and_entities() {
        let xml = "<robot name='r'><!-- <mass value='x'/> --><gazebo><inertial><mass value='x'/></inertial></gazebo>\
                   <link name='a&amp;b'><visual><geometry><box size='1 1 1'/></geometry>\
                   <material name='m'><color rgba='1 0 0 one'/></material></visual></link></robot>";
        assert!(
            message(xml).starts_with("URDF material 'm': <color rgba=\"1 0 0 one\">"),
            "{}",
            message(xml)
        );
        let ok = "<robot name='r'><transmission><mass value='x'/></transmission><link name='a'><inertial><mass value=' 2.5 '/></inertial></link></robot>";
        assert!(check(ok).is_ok());
    }
}
