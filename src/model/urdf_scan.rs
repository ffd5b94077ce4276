//! A scan of URDF text for numbers that do not read as numbers, naming where they are.
//!
//! urdf-rs reports a bad number as "custom: invalid float literal", without the element, the
//! attribute or the text, and it silently drops the tokens of a vector it cannot read
//! (`xyz="1 x 2 3"` reads as `[1, 2, 3]`). This scan runs before urdf-rs and checks every
//! numeric attribute the URDF format defines, in the elements where it defines them, with the
//! same reading urdf-rs uses (`str::parse::<f64>` of the trimmed text, vectors split on
//! whitespace): `link 'forearm': <inertial><mass value="np.float64(3.7)">: not a number
//! (line 12)`. Elements the format does not define (`<gazebo>`, `<transmission>`, ...) are not
//! looked into. What does not live here: the XML well-formedness check and the conversion
//! (urdf-rs and `urdf.rs`).

use crate::error::{Error, Result};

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
        // The tag's end, outside quotes.
        let mut j = lt + 1;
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
