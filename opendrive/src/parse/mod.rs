//! Streaming walk over the document (quick-xml): checks the root and the version, finds the
//! selected road and reads its `<planView>` and `<lanes>`. Every other road, and every element
//! that does not shape the lanes (elevation, superelevation, objects, signals, road marks, …), is
//! skipped unread; an element that would change the geometry and is not supported is an error.

use crate::attrs::{Attrs, Range};
use crate::error::{Error, ErrorKind};
use crate::model::{CurveKind, GeometryRecord, RoadRecord, push};
use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

mod lanes;

/// How many road ids an unknown-road error lists.
const LISTED_IDS: usize = 10;

/// One child element: its local name, its start tag, whether it is `<empty/>`, and where it is.
struct Child<'a> {
    name: String,
    start: BytesStart<'a>,
    empty: bool,
    byte: usize,
}

struct Parser<'a> {
    text: &'a str,
    reader: Reader<&'a [u8]>,
}

/// The roads seen while looking for the selected one.
#[derive(Default)]
struct Search {
    found: Option<RoadRecord>,
    count: usize,
    known: Vec<String>,
    version: Option<(String, String, usize)>,
}

/// Reads the road with id `wanted` (or, without one, the first road outside junctions).
pub(crate) fn read_road(text: &str, wanted: Option<&str>) -> Result<RoadRecord, Error> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut p = Parser { text, reader };
    let root = p.root()?;
    if root.name != "OpenDRIVE" {
        return Err(Error::at(
            ErrorKind::NotOpenDrive { root: root.name },
            None,
            Some(root.byte),
        ));
    }
    let mut search = Search::default();
    if !root.empty {
        p.children("OpenDRIVE", root.byte, |p, c| match c.name.as_str() {
            "header" => p.header(c, &mut search),
            "road" => p.road_element(c, wanted, &mut search),
            _ => p.skip(&c),
        })?;
        p.after_root()?;
    }
    let Some((major, minor, byte)) = search.version else {
        return Err(Error::at(
            ErrorKind::MissingElement {
                element: "header",
                parent: "OpenDRIVE".into(),
            },
            None,
            Some(root.byte),
        ));
    };
    let ok = major.trim() == "1" && matches!(minor.trim().parse::<u32>(), Ok(4..=7));
    if !ok {
        return Err(Error::at(
            ErrorKind::UnsupportedVersion { major, minor },
            None,
            Some(byte),
        ));
    }
    match (search.found, wanted) {
        (Some(road), _) => Ok(road),
        (None, None) => Err(Error::new(ErrorKind::NoRoad)),
        (None, Some(id)) => Err(Error::new(ErrorKind::UnknownRoad {
            id: id.to_string(),
            known: search.known,
            count: search.count,
        })),
    }
}

impl<'a> Parser<'a> {
    fn xml_error(&self, e: quick_xml::Error) -> Error {
        Error::at(
            ErrorKind::Xml {
                message: e.to_string(),
            },
            None,
            Some(self.reader.error_position() as usize),
        )
    }

    /// Byte offset of the `<` of the tag just read.
    fn tag_start(&self) -> usize {
        let end = (self.reader.buffer_position() as usize).min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .rposition(|&b| b == b'<')
            .unwrap_or(0)
    }

    fn child(&self, start: BytesStart<'a>, empty: bool) -> Child<'a> {
        let name = String::from_utf8_lossy(start.local_name().as_ref()).into_owned();
        Child {
            name,
            start,
            empty,
            byte: self.tag_start(),
        }
    }

    /// The root element (declarations, comments and processing instructions before it skipped).
    fn root(&mut self) -> Result<Child<'a>, Error> {
        loop {
            match self.reader.read_event().map_err(|e| self.xml_error(e))? {
                Event::Start(e) => return Ok(self.child(e, false)),
                Event::Empty(e) => return Ok(self.child(e, true)),
                Event::Eof => return Err(Error::new(ErrorKind::Empty)),
                Event::Text(_) | Event::CData(_) | Event::End(_) => {
                    return Err(Error::at(
                        ErrorKind::Xml {
                            message: "content before the root element".into(),
                        },
                        None,
                        Some(self.tag_start()),
                    ));
                }
                _ => {}
            }
        }
    }

    /// After the root element only comments, processing instructions and white space may follow.
    fn after_root(&mut self) -> Result<(), Error> {
        loop {
            match self.reader.read_event().map_err(|e| self.xml_error(e))? {
                Event::Eof => return Ok(()),
                Event::Comment(_) | Event::PI(_) | Event::Decl(_) => {}
                _ => {
                    return Err(Error::at(
                        ErrorKind::Xml {
                            message: "content after the root element".into(),
                        },
                        None,
                        Some(self.tag_start()),
                    ));
                }
            }
        }
    }

    /// Calls `f` for each child element of the element just opened (`parent`, at `parent_byte`);
    /// `f` must consume the child entirely. Returns at the parent's end tag.
    fn children(
        &mut self,
        parent: &str,
        parent_byte: usize,
        mut f: impl FnMut(&mut Self, Child<'a>) -> Result<(), Error>,
    ) -> Result<(), Error> {
        loop {
            match self.reader.read_event().map_err(|e| self.xml_error(e))? {
                Event::Start(e) => {
                    let c = self.child(e, false);
                    f(self, c)?;
                }
                Event::Empty(e) => {
                    let c = self.child(e, true);
                    f(self, c)?;
                }
                Event::End(_) => return Ok(()),
                Event::Eof => {
                    return Err(Error::at(
                        ErrorKind::Xml {
                            message: format!("the file ends inside <{parent}>"),
                        },
                        None,
                        Some(parent_byte),
                    ));
                }
                _ => {}
            }
        }
    }

    /// Skips a child element and everything inside it.
    fn skip(&mut self, c: &Child<'a>) -> Result<(), Error> {
        if !c.empty {
            self.reader
                .read_to_end(c.start.name())
                .map_err(|e| self.xml_error(e))?;
        }
        Ok(())
    }

    /// The children of `c` are only allowed to be `<userData>` (skipped): the curve and record
    /// elements are leaves.
    fn leaf(&mut self, c: &Child<'a>) -> Result<(), Error> {
        if c.empty {
            return Ok(());
        }
        let parent = c.name.clone();
        self.children(&parent, c.byte, |p, g| p.ignorable(&g, &parent))
    }

    /// Skips `<userData>` and `<dataQuality>`; any other element is unsupported in `parent`.
    fn ignorable(&mut self, c: &Child<'a>, parent: &str) -> Result<(), Error> {
        match c.name.as_str() {
            "userData" | "dataQuality" => self.skip(c),
            _ => Err(Error::at(
                ErrorKind::UnsupportedElement {
                    element: c.name.clone(),
                    parent: parent.to_string(),
                },
                None,
                Some(c.byte),
            )),
        }
    }

    fn duplicate(c: &Child<'a>, parent: &str) -> Error {
        Error::at(
            ErrorKind::DuplicateElement {
                element: c.name.clone(),
                parent: parent.to_string(),
            },
            None,
            Some(c.byte),
        )
    }

    fn header(&mut self, c: Child<'a>, search: &mut Search) -> Result<(), Error> {
        if search.version.is_some() {
            return Err(Self::duplicate(&c, "OpenDRIVE"));
        }
        let a = Attrs::read(&c.start, "header", c.byte)?;
        let major = a.str("revMajor")?.to_string();
        let minor = a.str("revMinor")?.to_string();
        search.version = Some((major, minor, c.byte));
        self.skip(&c)
    }

    fn road_element(
        &mut self,
        c: Child<'a>,
        wanted: Option<&str>,
        search: &mut Search,
    ) -> Result<(), Error> {
        let a = Attrs::read(&c.start, "road", c.byte)?;
        let id = a.str("id")?.to_string();
        let with_road = |mut e: Error| {
            e.road = Some(id.clone());
            e
        };
        search.count += 1;
        if search.known.len() < LISTED_IDS {
            push(&mut search.known, id.clone(), "road ids")?;
        }
        // `junction` is needed of the road asked for, and of every road looked at for the default.
        let junction = || -> Result<String, Error> {
            Ok(a.str("junction").map_err(with_road)?.trim().to_string())
        };
        let selected = match (wanted, &search.found) {
            (_, Some(found)) if found.id == id => {
                return Err(with_road(Error::at(
                    ErrorKind::DuplicateRoad,
                    None,
                    Some(c.byte),
                )));
            }
            (Some(w), _) => w == id,
            (None, found) => found.is_none() && junction()? == "-1",
        };
        if !selected {
            return self.skip(&c);
        }
        let junction = junction()?;
        if junction != "-1" {
            return Err(with_road(Error::at(
                ErrorKind::JunctionRoad { junction },
                None,
                Some(c.byte),
            )));
        }
        let road = self.road(c, &a, id.clone()).map_err(with_road)?;
        search.found = Some(road);
        Ok(())
    }

    fn road(&mut self, c: Child<'a>, a: &Attrs, id: String) -> Result<RoadRecord, Error> {
        let left_hand_traffic = match a.opt_str("rule").map(str::trim) {
            None | Some("RHT") => false,
            Some("LHT") => true,
            Some(_) => return Err(a.bad_value("rule", "RHT or LHT")),
        };
        let mut road = RoadRecord {
            id,
            length: a.f64("length", Range::Station)?,
            left_hand_traffic,
            geometries: Vec::new(),
            lane_offsets: Vec::new(),
            sections: Vec::new(),
            has_lanes: false,
            byte: c.byte,
        };
        let mut has_plan_view = false;
        if !c.empty {
            self.children("road", c.byte, |p, g| match g.name.as_str() {
                "planView" if has_plan_view => Err(Self::duplicate(&g, "road")),
                "planView" => {
                    has_plan_view = true;
                    p.plan_view(&g, &mut road.geometries)
                }
                "lanes" if road.has_lanes => Err(Self::duplicate(&g, "road")),
                "lanes" => {
                    road.has_lanes = true;
                    p.lanes(&g, &mut road)
                }
                _ => p.skip(&g),
            })?;
        }
        if !has_plan_view || road.geometries.is_empty() {
            let (element, parent) = if has_plan_view {
                ("geometry", "planView")
            } else {
                ("planView", "road")
            };
            return Err(Error::at(
                ErrorKind::MissingElement {
                    element,
                    parent: parent.into(),
                },
                None,
                Some(road.byte),
            ));
        }
        Ok(road)
    }

    fn plan_view(&mut self, c: &Child<'a>, out: &mut Vec<GeometryRecord>) -> Result<(), Error> {
        if c.empty {
            return Ok(());
        }
        self.children("planView", c.byte, |p, g| match g.name.as_str() {
            "geometry" => {
                let r = p.geometry(&g)?;
                push(out, r, "planView geometries")
            }
            _ => p.ignorable(&g, "planView"),
        })
    }

    fn geometry(&mut self, c: &Child<'a>) -> Result<GeometryRecord, Error> {
        let a = Attrs::read(&c.start, "geometry", c.byte)?;
        let (s, x, y) = (
            a.f64("s", Range::Station)?,
            a.f64("x", Range::Coordinate)?,
            a.f64("y", Range::Coordinate)?,
        );
        let (hdg, length) = (
            a.f64("hdg", Range::Heading)?,
            a.f64("length", Range::Length)?,
        );
        let mut kind = None;
        if !c.empty {
            self.children("geometry", c.byte, |p, g| {
                let k = match g.name.as_str() {
                    "line" => CurveKind::Line,
                    "arc" => {
                        let a = Attrs::read(&g.start, "arc", g.byte)?;
                        CurveKind::Arc {
                            curvature: a.f64("curvature", Range::Curvature)?,
                        }
                    }
                    "spiral" => {
                        let a = Attrs::read(&g.start, "spiral", g.byte)?;
                        CurveKind::Spiral {
                            start: a.f64("curvStart", Range::Curvature)?,
                            end: a.f64("curvEnd", Range::Curvature)?,
                        }
                    }
                    "poly3" => {
                        let a = Attrs::read(&g.start, "poly3", g.byte)?;
                        CurveKind::Poly3 {
                            coef: a.coefficients(["a", "b", "c", "d"])?,
                        }
                    }
                    "paramPoly3" => param_poly3(&Attrs::read(&g.start, "paramPoly3", g.byte)?)?,
                    _ => return p.ignorable(&g, "geometry"),
                };
                if kind.is_some() {
                    return Err(Self::duplicate(&g, "geometry"));
                }
                kind = Some(k);
                p.leaf(&g)
            })?;
        }
        let kind = kind.ok_or_else(|| {
            Error::at(
                ErrorKind::MissingElement {
                    element: "line|arc|spiral|poly3|paramPoly3",
                    parent: "geometry".into(),
                },
                None,
                Some(c.byte),
            )
        })?;
        Ok(GeometryRecord {
            s,
            x,
            y,
            hdg,
            length,
            kind,
            byte: c.byte,
        })
    }
}

fn param_poly3(a: &Attrs) -> Result<CurveKind, Error> {
    // OpenDRIVE 1.4 has no pRange (p ∈ [0, 1]); later versions default to normalized too.
    let normalized = match a.opt_str("pRange").map(str::trim) {
        None | Some("normalized") => true,
        Some("arcLength") => false,
        Some(_) => return Err(a.bad_value("pRange", "arcLength or normalized")),
    };
    Ok(CurveKind::ParamPoly3 {
        u: a.coefficients(["aU", "bU", "cU", "dU"])?,
        v: a.coefficients(["aV", "bV", "cV", "dV"])?,
        normalized,
    })
}
