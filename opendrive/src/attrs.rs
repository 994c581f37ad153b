//! Attribute access for one element: required/optional values, numbers checked for being finite
//! and within the ranges this reader accepts (see the limits in the crate root).

use crate::error::{Error, ErrorKind};
use crate::{MAX_COORDINATE, MAX_CURVATURE, MAX_HEADING};
use quick_xml::events::BytesStart;

/// What a numeric attribute may hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Range {
    /// Any finite number (polynomial coefficients).
    Finite,
    /// A station or offset along the road: 0 ≤ v ≤ [`MAX_COORDINATE`].
    Station,
    /// A length: 0 < v ≤ [`MAX_COORDINATE`].
    Length,
    /// A coordinate: |v| ≤ [`MAX_COORDINATE`].
    Coordinate,
    /// A heading: |v| ≤ [`MAX_HEADING`].
    Heading,
    /// A curvature: |v| ≤ [`MAX_CURVATURE`].
    Curvature,
}

impl Range {
    fn accepts(self, v: f64) -> bool {
        match self {
            Range::Finite => true,
            Range::Station => (0.0..=MAX_COORDINATE).contains(&v),
            Range::Length => v > 0.0 && v <= MAX_COORDINATE,
            Range::Coordinate => v.abs() <= MAX_COORDINATE,
            Range::Heading => v.abs() <= MAX_HEADING,
            Range::Curvature => v.abs() <= MAX_CURVATURE,
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Range::Finite => "finite",
            Range::Station => "in [0, 1e8] m",
            Range::Length => "in (0, 1e8] m",
            Range::Coordinate => "in [-1e8, 1e8] m",
            Range::Heading => "in [-1e4, 1e4] rad",
            Range::Curvature => "in [-1, 1] 1/m (radius ≥ 1 m)",
        }
    }
}

/// The attributes of one element, unescaped (errors name the element and its position; the
/// road id is added by the caller).
pub(crate) struct Attrs {
    element: &'static str,
    list: Vec<(String, String)>,
    byte: usize,
}

impl Attrs {
    /// Reads the attributes of `e` (named `element`, starting at byte offset `byte`).
    pub fn read(e: &BytesStart<'_>, element: &'static str, byte: usize) -> Result<Attrs, Error> {
        let xml_error = |message: String| Error::at(ErrorKind::Xml { message }, None, Some(byte));
        let mut list = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| xml_error(format!("in <{element}>: {err}")))?;
            let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
            let value = a
                .unescape_value()
                .map_err(|err| xml_error(format!("in <{element}> attribute '{key}': {err}")))?
                .into_owned();
            crate::model::push(&mut list, (key, value), "attributes")?;
        }
        Ok(Attrs {
            element,
            list,
            byte,
        })
    }

    fn error(&self, kind: ErrorKind) -> Error {
        Error::at(kind, None, Some(self.byte))
    }

    /// The attribute's text, if present.
    pub fn opt_str(&self, name: &str) -> Option<&str> {
        self.list
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The attribute's text; an error when missing.
    pub fn str(&self, name: &'static str) -> Result<&str, Error> {
        self.opt_str(name).ok_or_else(|| {
            self.error(ErrorKind::MissingAttribute {
                element: self.element.to_string(),
                attribute: name,
            })
        })
    }

    /// A required number within `range`.
    pub fn f64(&self, name: &'static str, range: Range) -> Result<f64, Error> {
        let text = self.str(name)?;
        let v = text
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                self.error(ErrorKind::BadNumber {
                    element: self.element.to_string(),
                    attribute: name,
                    text: text.to_string(),
                })
            })?;
        if !range.accepts(v) {
            return Err(self.error(ErrorKind::OutOfRange {
                element: self.element.to_string(),
                attribute: name,
                value: v,
                range: range.describe(),
            }));
        }
        Ok(v)
    }

    /// Four required finite numbers (polynomial coefficients).
    pub fn coefficients(&self, names: [&'static str; 4]) -> Result<[f64; 4], Error> {
        Ok([
            self.f64(names[0], Range::Finite)?,
            self.f64(names[1], Range::Finite)?,
            self.f64(names[2], Range::Finite)?,
            self.f64(names[3], Range::Finite)?,
        ])
    }

    /// A required integer.
    pub fn int(&self, name: &'static str) -> Result<i32, Error> {
        let text = self.str(name)?;
        text.trim().parse::<i32>().map_err(|_| {
            self.error(ErrorKind::BadValue {
                element: self.element.to_string(),
                attribute: name,
                text: text.to_string(),
                expected: "an integer",
            })
        })
    }

    /// An error saying the attribute's text is not what was expected.
    pub fn bad_value(&self, name: &'static str, expected: &'static str) -> Error {
        self.error(ErrorKind::BadValue {
            element: self.element.to_string(),
            attribute: name,
            text: self.opt_str(name).unwrap_or_default().to_string(),
            expected,
        })
    }
}
