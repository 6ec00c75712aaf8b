//! A lexical pre-scan of the URDF's element tree.
//!
//! urdf-rs keeps only `<link>`, `<joint>` and `<material>` and drops every
//! other element without a word, and it fills a missing `<limit>` with zeros.
//! To never build a silently wrong model, the loader first lists every
//! element with its path and attributes here, then rejects or warns about
//! what it does not model. This is not a validating XML parser: urdf-rs
//! parses the document proper (and reports malformed XML); the scan only has
//! to find element names and attributes in text that urdf-rs accepted.

/// One element start tag found in the document.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ScannedElement {
    /// Element names from the root down to this one (`["robot", "joint", "limit"]`).
    pub path: Vec<String>,
    /// The element's attributes, in document order.
    pub attributes: Vec<(String, String)>,
    /// The `name` attribute of the nearest enclosing (or own) `<link>` or
    /// `<joint>`, if any: the element named in warnings and errors.
    pub owner: Option<String>,
}

impl ScannedElement {
    /// The value of attribute `name`.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The element's own name (last entry of the path).
    pub fn name(&self) -> &str {
        self.path.last().map_or("", String::as_str)
    }

    /// The name of the parent element, `""` at the root.
    pub fn parent(&self) -> &str {
        let n = self.path.len();
        if n >= 2 { &self.path[n - 2] } else { "" }
    }
}

/// Lists every element start tag of `xml` in document order. Returns an
/// error message for text the scanner cannot follow (an unterminated tag or
/// comment, mismatched end tags).
pub(crate) fn scan_elements(xml: &str) -> Result<Vec<ScannedElement>, String> {
    let mut out = Vec::new();
    // Stack of (element name, owner name) of open elements.
    let mut stack: Vec<(String, Option<String>)> = Vec::new();
    let mut rest = xml;
    while let Some(start) = rest.find('<') {
        rest = &rest[start..];
        if let Some(after) = rest.strip_prefix("<!--") {
            let end = after.find("-->").ok_or("unterminated comment")?;
            rest = &after[end + 3..];
        } else if let Some(after) = rest.strip_prefix("<![CDATA[") {
            let end = after.find("]]>").ok_or("unterminated CDATA section")?;
            rest = &after[end + 3..];
        } else if let Some(after) = rest.strip_prefix("<?") {
            let end = after
                .find("?>")
                .ok_or("unterminated processing instruction")?;
            rest = &after[end + 2..];
        } else if let Some(after) = rest.strip_prefix("<!") {
            let end = after.find('>').ok_or("unterminated declaration")?;
            rest = &after[end + 1..];
        } else if let Some(after) = rest.strip_prefix("</") {
            let end = after.find('>').ok_or("unterminated end tag")?;
            let name = after[..end].trim();
            match stack.pop() {
                Some((open, _)) if open == name => {}
                _ => return Err(format!("unexpected end tag </{name}>")),
            }
            rest = &after[end + 1..];
        } else {
            let (tag, self_closing, remaining) = split_start_tag(&rest[1..])?;
            let (name, attributes) = parse_tag(tag)?;
            let own_name = attributes
                .iter()
                .find(|(k, _)| k == "name")
                .map(|(_, v)| v.clone());
            let owner = if name == "link" || name == "joint" {
                own_name
            } else {
                stack.last().and_then(|(_, o)| o.clone())
            };
            let mut path: Vec<String> = stack.iter().map(|(n, _)| n.clone()).collect();
            path.push(name.clone());
            out.push(ScannedElement {
                path,
                attributes,
                owner: owner.clone(),
            });
            if !self_closing {
                stack.push((name, owner));
            }
            rest = remaining;
        }
    }
    if let Some((open, _)) = stack.last() {
        return Err(format!("element <{open}> is not closed"));
    }
    Ok(out)
}

/// Splits the text after `<` into the tag body, whether it is self-closing,
/// and the text after `>`. Quoted attribute values may contain `>`.
fn split_start_tag(text: &str) -> Result<(&str, bool, &str), String> {
    let mut quote: Option<char> = None;
    for (i, c) in text.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '>') => {
                let body = &text[..i];
                return Ok(match body.strip_suffix('/') {
                    Some(b) => (b, true, &text[i + 1..]),
                    None => (body, false, &text[i + 1..]),
                });
            }
            (None, _) => {}
        }
    }
    Err("unterminated start tag".to_owned())
}

/// Parses `name attr="v" attr2='w'` into the name and attributes.
fn parse_tag(body: &str) -> Result<(String, Vec<(String, String)>), String> {
    let body = body.trim();
    let name_end = body.find(|c: char| c.is_whitespace()).unwrap_or(body.len());
    let name = body[..name_end].to_owned();
    if name.is_empty() {
        return Err("start tag without a name".to_owned());
    }
    let mut attributes = Vec::new();
    let mut rest = body[name_end..].trim_start();
    while !rest.is_empty() {
        let eq = rest
            .find('=')
            .ok_or_else(|| format!("<{name}>: attribute without a value"))?;
        let key = rest[..eq].trim().to_owned();
        let after = rest[eq + 1..].trim_start();
        let quote = after
            .chars()
            .next()
            .filter(|c| *c == '"' || *c == '\'')
            .ok_or_else(|| format!("<{name}>: attribute `{key}` is not quoted"))?;
        let value_end = after[1..]
            .find(quote)
            .ok_or_else(|| format!("<{name}>: attribute `{key}` is not terminated"))?;
        attributes.push((key, after[1..=value_end].to_owned()));
        rest = after[value_end + 2..].trim_start();
    }
    Ok((name, attributes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_paths_owners_and_attributes() {
        let xml = r#"<?xml version="1.0"?>
            <!-- a <joint> in a comment is not an element -->
            <robot name="r">
              <link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
              <joint name="j" type='revolute'><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
            </robot>"#;
        let elements = scan_elements(xml).unwrap();
        let names: Vec<&str> = elements.iter().map(ScannedElement::name).collect();
        assert_eq!(
            names,
            [
                "robot",
                "link",
                "collision",
                "geometry",
                "box",
                "joint",
                "limit"
            ]
        );
        let limit = &elements[6];
        assert_eq!(limit.path, ["robot", "joint", "limit"]);
        assert_eq!(limit.owner.as_deref(), Some("j"));
        assert_eq!(limit.attribute("upper"), Some("1"));
        assert_eq!(elements[5].attribute("type"), Some("revolute"));
        assert_eq!(elements[4].owner.as_deref(), Some("a"));
    }

    #[test]
    fn quoted_gt_does_not_end_a_tag() {
        let elements = scan_elements(r#"<robot name="a>b"><link name="x"/></robot>"#).unwrap();
        assert_eq!(elements[0].attribute("name"), Some("a>b"));
        assert_eq!(elements[1].name(), "link");
    }

    #[test]
    fn malformed_text_is_an_error() {
        assert!(scan_elements("<robot><link></robot>").is_err());
        assert!(scan_elements("<robot").is_err());
        assert!(scan_elements("<robot><!-- x </robot>").is_err());
    }
}
