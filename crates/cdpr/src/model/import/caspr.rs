//! CASPR models (the MATLAB toolbox of D. Lau et al.: a bodies XML and a cables XML per
//! robot) to a [`RobotSpec`], for single-rigid-body robots, spatial or planar.
//!
//! What is read (CASPR's meaning, from its loaders `BodyModelRigid`, `CableModelIdeal`,
//! `CableAttachmentPoint`):
//!
//! - bodies: exactly one `<link_rigid>` whose `<parent><num>` is 0; its `<joint type>` gives
//!   the motion pattern; `<physical>`: `<mass>`, `<com_location>` (from the joint frame's
//!   origin, in the body frame: our `com_m`) and `<inertia ref="com"|"joint">` with
//!   `Ixx … Iyz` (tensor entries; about the COM, or about the joint origin, in which case
//!   the parallel-axis term `m (|r|² I − r rᵀ)` is removed); `<parent><location>` (the joint
//!   origin in the base frame: anchors are shifted by it, so our pose positions are CASPR's
//!   joint coordinates).
//! - cables: the `<cable_set>` chosen (or the file's `default_cable_set`, or the only one);
//!   per `<cable_ideal>` / `<cable_linear_spring>`: `<force_min>`, `<force_max>` (our
//!   `tension_min_n`, `tension_max_n`) and two `<attachment>`s, on `<link>` 0 (the anchor) and
//!   1 (the platform attachment, from the joint origin if `attachment_reference="joint"`,
//!   from the COM if `"com"`).
//!
//! Joint types: `SPATIAL`, `SPATIAL_EULER_XYZ`, `SPATIAL_QUATERNION` → `3R3T`; `T_XYZ` →
//! `3T`; `PLANAR_XZ` → `1R2T` as is; `PLANAR_XY` → `1R2T` by the rotation `(x, y, z) →
//! (x, −z, y)` (CASPR's y becomes our z; its rotation θ about z is our `ry = −θ`);
//! `PLANAR_YZ` → `1R2T` by `(x, y, z) → (y, −x, z)`; `P_XY` → `2T` like `PLANAR_XY`. Gravity:
//! CASPR's is `−9.81 ẑ` in its base frame, normal to an x–y plane of motion; a planar x–y
//! model keeps it so by default ([`PlanarGravity::OutOfPlane`], the same statics as CASPR)
//! or stands in a vertical plane ([`PlanarGravity::InPlane`], gravity along CASPR's −y).
//!
//! Not mapped (a note says so, or an [`ImportError::Unsupported`] when the robot would be a
//! different one): several links, other joint types, multi-segment cable routing, pulley
//! attachments, passive and variable-stiffness cables, a linear spring's `K` (our stretch
//! comes from the cable material), trajectories, operational spaces, `q_initial` / `q_min`
//! / `q_max`, and CASPR's Euler-XYZ angles (ours are roll-pitch-yaw, SPEC §1: only zero
//! rotations coincide). CASPR has no cable diameter or material: [`CasprOptions`] gives them.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node};

use super::ImportError;
use crate::model::{CableDefaultsSpec, CableSpec, PlatformSpec, RobotSpec};
use crate::{Material, Motion, Robot};

crate::named_enum! {
    /// Where gravity points for a CASPR model planar in its x–y plane (module docs).
    pub enum PlanarGravity: "planar gravity" {
        /// Normal to the plane of motion, as in CASPR (`gravity_m_s2 = [0, 9.81, 0]` after
        /// the axis change): the same statics as CASPR; cables sag out of the plane.
        OutOfPlane = "out-of-plane",
        /// In the plane, along CASPR's −y (our −z): the robot stands in a vertical plane.
        InPlane = "in-plane",
    }
}

/// Settings of [`import`].
#[derive(Debug, Clone, PartialEq)]
pub struct CasprOptions {
    /// The `<cable_set id>` to import. Default `None`: the file's `default_cable_set` (or
    /// its only set).
    pub cable_set: Option<String>,
    /// Cable diameter, m (> 0). Default 0.004 m: CASPR models carry no cable properties;
    /// 4 mm steel wire rope breaks at ~10 kN, above every bundled model's `force_max`.
    pub diameter_m: f64,
    /// Cable material. Default steel.
    pub material: Material,
    /// Raise every cable's minimum tension to at least this, N. Default `None` (CASPR's
    /// `force_min`, often 0: fine for straight and elastic cables, but a sagging cable
    /// cannot hang at 0 N, SPEC §7.1).
    pub tension_min_n: Option<f64>,
    /// Robot name. Default `None`: the bodies file's name without `_bodies.xml`.
    pub name: Option<String>,
    /// Gravity of a planar x–y model. Default [`PlanarGravity::OutOfPlane`] (CASPR's).
    pub planar_gravity: PlanarGravity,
}

impl Default for CasprOptions {
    fn default() -> Self {
        CasprOptions {
            cable_set: None,
            diameter_m: 0.004,
            material: Material::Steel,
            tension_min_n: None,
            name: None,
            planar_gravity: PlanarGravity::OutOfPlane,
        }
    }
}

/// An XML file's name (for messages) and text.
#[derive(Debug, Clone, Copy)]
pub struct XmlFile<'a> {
    /// File name as given.
    pub file: &'a str,
    /// Its contents.
    pub text: &'a str,
}

/// A converted model: the spec (already validated), the cable set used, and notes on the
/// mapping (what was assumed or left out).
#[derive(Debug, Clone, PartialEq)]
pub struct CasprImport {
    /// The robot file.
    pub spec: RobotSpec,
    /// The `<cable_set id>` imported.
    pub cable_set: String,
    /// One line each: provenance, assumptions, what was not mapped.
    pub notes: Vec<String>,
}

impl CasprImport {
    /// The robot file as TOML with the notes as `#` comments on top (loads back to the same
    /// robot).
    pub fn to_toml(&self) -> String {
        let mut out = String::new();
        for n in &self.notes {
            out.push_str("# ");
            out.push_str(n);
            out.push('\n');
        }
        out.push_str(&self.spec.to_toml());
        out
    }
}

/// Reads and converts the two files (see [`import`]).
pub fn import_files(
    bodies: &Path,
    cables: &Path,
    options: &CasprOptions,
) -> Result<CasprImport, ImportError> {
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| ImportError::Io {
            file: p.display().to_string(),
            reason: e.to_string(),
        })
    };
    let (b, c) = (read(bodies)?, read(cables)?);
    let (bf, cf) = (bodies.display().to_string(), cables.display().to_string());
    import(
        XmlFile {
            file: &bf,
            text: &b,
        },
        XmlFile {
            file: &cf,
            text: &c,
        },
        options,
    )
}

/// Converts a CASPR bodies XML and cables XML (module docs).
pub fn import(
    bodies: XmlFile,
    cables: XmlFile,
    options: &CasprOptions,
) -> Result<CasprImport, ImportError> {
    let bdoc = parse(bodies)?;
    let cdoc = parse(cables)?;
    let b = Xml {
        file: bodies.file,
        doc: &bdoc,
    };
    let c = Xml {
        file: cables.file,
        doc: &cdoc,
    };
    let body = read_body(&b)?;
    let (set, raw_cables) = read_cables(&c, options.cable_set.as_deref())?;
    convert(bodies.file, cables.file, body, set, raw_cables, options)
}

fn parse(f: XmlFile) -> Result<Document, ImportError> {
    Document::parse(f.text).map_err(|e| {
        let p = e.pos();
        ImportError::Xml {
            file: f.file.to_string(),
            line: p.row,
            column: p.col,
            reason: e.to_string(),
        }
    })
}

/// A parsed file and its name, with the element helpers.
struct Xml<'a, 'input> {
    file: &'a str,
    doc: &'a Document<'input>,
}

impl<'a, 'input> Xml<'a, 'input> {
    fn line(&self, n: Node) -> u32 {
        self.doc.text_pos_at(n.range().start).row
    }

    fn error(&self, n: Node, element: &str, reason: impl Into<String>) -> ImportError {
        ImportError::Element {
            file: self.file.to_string(),
            line: self.line(n),
            element: element.to_string(),
            reason: reason.into(),
        }
    }

    fn unsupported(&self, n: Node, reason: impl Into<String>) -> ImportError {
        ImportError::Unsupported {
            file: self.file.to_string(),
            line: self.line(n),
            element: n.tag_name().name().to_string(),
            reason: reason.into(),
        }
    }

    /// The first element `tag` inside `n` (at any depth, as CASPR's loaders look it up).
    fn find(&self, n: Node<'a, 'input>, tag: &str) -> Result<Node<'a, 'input>, ImportError> {
        n.descendants()
            .find(|d| d.is_element() && *d != n && d.has_tag_name(tag))
            .ok_or_else(|| {
                self.error(
                    n,
                    tag,
                    format!("missing (inside <{}>)", n.tag_name().name()),
                )
            })
    }

    fn attr(&self, n: Node<'a, 'input>, name: &str) -> Result<&'a str, ImportError> {
        n.attribute(name).ok_or_else(|| {
            let e = format!("{}@{name}", n.tag_name().name());
            self.error(n, &e, "attribute missing")
        })
    }

    fn text(&self, n: Node<'a, 'input>) -> &'a str {
        n.text().unwrap_or("").trim()
    }

    fn numbers(&self, n: Node<'a, 'input>, count: usize) -> Result<Vec<f64>, ImportError> {
        let tag = n.tag_name().name();
        let text = self.text(n);
        let values: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse).collect();
        match values {
            Ok(v) if v.len() == count && v.iter().all(|x: &f64| x.is_finite()) => Ok(v),
            _ => Err(self.error(
                n,
                tag,
                format!("expected {count} finite number(s), got `{text}`"),
            )),
        }
    }

    fn number(&self, parent: Node<'a, 'input>, tag: &str) -> Result<f64, ImportError> {
        Ok(self.numbers(self.find(parent, tag)?, 1)?[0])
    }

    fn vector(&self, parent: Node<'a, 'input>, tag: &str) -> Result<Vector3<f64>, ImportError> {
        let v = self.numbers(self.find(parent, tag)?, 3)?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    }

    fn elements(n: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> {
        n.children().filter(|c| c.is_element())
    }
}

/// What the bodies file says about the one rigid link.
struct Body {
    name: String,
    joint: String,
    motion: Motion,
    frame: Frame,
    mass_kg: f64,
    com_m: Vector3<f64>,
    inertia: Matrix3<f64>,
    parent_location_m: Vector3<f64>,
}

fn read_body(x: &Xml) -> Result<Body, ImportError> {
    let root = x.doc.root_element();
    let links = match root.tag_name().name() {
        "links" => root,
        "bodies_system" => x.find(root, "links")?,
        other => {
            return Err(x.error(
                root,
                other,
                "the root element of a CASPR bodies file is <bodies_system> (or <links>)",
            ))
        }
    };
    let all: Vec<Node> = Xml::elements(links).collect();
    if let Some(other) = all.iter().find(|n| !n.has_tag_name("link_rigid")) {
        return Err(x.unsupported(*other, "only <link_rigid> links are supported"));
    }
    let link = match all.as_slice() {
        [one] => *one,
        [] => return Err(x.error(links, "link_rigid", "no link in <links>")),
        [_, second, ..] => {
            return Err(x.unsupported(
                *second,
                format!(
                    "{} links: only single-rigid-body models (one <link_rigid>) can be imported",
                    all.len()
                ),
            ))
        }
    };
    let joint_node = x.find(link, "joint")?;
    let joint = x.attr(joint_node, "type")?.to_string();
    let (motion, frame) = match joint.as_str() {
        "SPATIAL" | "SPATIAL_EULER_XYZ" | "SPATIAL_QUATERNION" => (Motion::Spatial6, Frame::Same),
        "T_XYZ" => (Motion::Point3, Frame::Same),
        "PLANAR_XZ" => (Motion::Planar3, Frame::Same),
        "PLANAR_XY" => (Motion::Planar3, Frame::PlanarXy),
        "PLANAR_YZ" => (Motion::Planar3, Frame::PlanarYz),
        "P_XY" => (Motion::Planar2, Frame::PlanarXy),
        other => {
            return Err(x.unsupported(
                joint_node,
                format!(
                    "joint type `{other}` is not a cable-robot platform motion we model \
                     (expected SPATIAL, SPATIAL_EULER_XYZ, SPATIAL_QUATERNION, T_XYZ, \
                     PLANAR_XY, PLANAR_XZ, PLANAR_YZ or P_XY)"
                ),
            ))
        }
    };
    let physical = x.find(link, "physical")?;
    let mass_kg = x.number(physical, "mass")?;
    let com_m = x.vector(physical, "com_location")?;
    let inertia_node = x.find(physical, "inertia")?;
    let mut entries = [0.0; 6];
    for (e, tag) in entries
        .iter_mut()
        .zip(["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"])
    {
        *e = x.number(inertia_node, tag)?;
    }
    let [ixx, iyy, izz, ixy, ixz, iyz] = entries;
    let about = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let inertia = match x.attr(inertia_node, "ref")? {
        "com" => about,
        // Parallel axes: I_G = I_O − m (|r|² 1 − r rᵀ), as CASPR's loader does.
        "joint" => {
            about
                - mass_kg * (Matrix3::identity() * com_m.norm_squared() - com_m * com_m.transpose())
        }
        other => {
            return Err(x.error(
                inertia_node,
                "inertia@ref",
                format!("expected `com` or `joint`, got `{other}`"),
            ))
        }
    };
    let parent = x.find(link, "parent")?;
    let parent_num = x.number(parent, "num")?;
    if parent_num != 0.0 {
        return Err(x.unsupported(
            parent,
            format!("the link's parent is link {parent_num}: only a platform on the base (parent 0) can be imported"),
        ));
    }
    let parent_location_m = x.vector(parent, "location")?;
    Ok(Body {
        name: link.attribute("name").unwrap_or("").to_string(),
        joint,
        motion,
        frame,
        mass_kg,
        com_m,
        inertia,
        parent_location_m,
    })
}

/// One cable as CASPR states it.
struct RawCable {
    name: String,
    spring: bool,
    force_min_n: f64,
    force_max_n: f64,
    anchor_m: Vector3<f64>,
    /// The platform attachment and whether it is given from the COM.
    attachment_m: Vector3<f64>,
    from_com: bool,
}

fn read_cables(x: &Xml, wanted: Option<&str>) -> Result<(String, Vec<RawCable>), ImportError> {
    let root = x.doc.root_element();
    if !root.has_tag_name("cables") {
        return Err(x.error(
            root,
            root.tag_name().name(),
            "the root element of a CASPR cables file is <cables>",
        ));
    }
    let sets: Vec<Node> = Xml::elements(root)
        .filter(|n| n.has_tag_name("cable_set"))
        .collect();
    let ids: Vec<&str> = sets
        .iter()
        .map(|s| s.attribute("id").unwrap_or(""))
        .collect();
    let id = match (wanted, root.attribute("default_cable_set")) {
        (Some(w), _) => w,
        (None, Some(d)) => d,
        (None, None) if sets.len() == 1 => ids[0],
        (None, None) => {
            return Err(x.error(
                root,
                "cables@default_cable_set",
                format!("no default cable set; choose one of: {}", ids.join(", ")),
            ))
        }
    };
    let Some(set) = sets.iter().find(|s| s.attribute("id") == Some(id)) else {
        return Err(x.error(
            root,
            "cable_set",
            format!("no cable set `{id}` (the file has: {})", ids.join(", ")),
        ));
    };
    let mut out = Vec::new();
    for cable in Xml::elements(*set) {
        let spring = match cable.tag_name().name() {
            "cable_ideal" => false,
            "cable_linear_spring" => true,
            other => {
                return Err(x.unsupported(
                    cable,
                    format!("cable type `{other}` (expected cable_ideal or cable_linear_spring)"),
                ))
            }
        };
        let name = cable.attribute("name").unwrap_or("").to_string();
        let from_com = match x.attr(cable, "attachment_reference")? {
            "joint" => false,
            "com" => true,
            other => {
                let e = format!("{}@attachment_reference", cable.tag_name().name());
                return Err(x.error(
                    cable,
                    &e,
                    format!("expected `joint` or `com`, got `{other}`"),
                ));
            }
        };
        let props = x.find(cable, "properties")?;
        let force_min_n = x.number(props, "force_min")?;
        let force_max_n = x.number(props, "force_max")?;
        let attachments = x.find(cable, "attachments")?;
        let points: Vec<Node> = Xml::elements(attachments).collect();
        if let Some(p) = points.iter().find(|p| !p.has_tag_name("attachment")) {
            return Err(x.unsupported(
                *p,
                "only point attachments: pulleys are not mapped (add a `pulley` to the cable in the TOML by hand, SPEC §7.3)",
            ));
        }
        if points.len() != 2 {
            return Err(x.unsupported(
                attachments,
                format!(
                    "cable `{name}` has {} attachments: only one anchor and one platform point (no multi-segment routing)",
                    points.len()
                ),
            ));
        }
        let mut anchor = None;
        let mut platform = None;
        for p in &points {
            let link = x.number(*p, "link")?;
            let loc = x.vector(*p, "location")?;
            let slot = if link == 0.0 {
                &mut anchor
            } else if link == 1.0 {
                &mut platform
            } else {
                return Err(x.error(
                    *p,
                    "link",
                    format!("link {link}: the model has links 0 (base) and 1 (platform)"),
                ));
            };
            if slot.replace(loc).is_some() {
                return Err(x.error(
                    attachments,
                    "attachment",
                    format!("cable `{name}` has two attachments on link {link}"),
                ));
            }
        }
        let (Some(anchor_m), Some(attachment_m)) = (anchor, platform) else {
            return Err(x.error(
                attachments,
                "attachment",
                format!("cable `{name}` needs one attachment on link 0 and one on link 1"),
            ));
        };
        out.push(RawCable {
            name,
            spring,
            force_min_n,
            force_max_n,
            anchor_m,
            attachment_m,
            from_com,
        });
    }
    Ok((id.to_string(), out))
}

/// The axis change of a planar model (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Frame {
    Same,
    PlanarXy,
    PlanarYz,
}

impl Frame {
    /// The rotation `T` with `ours = T · caspr`.
    fn matrix(self) -> Matrix3<f64> {
        match self {
            Frame::Same => Matrix3::identity(),
            Frame::PlanarXy => Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
            Frame::PlanarYz => Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
        }
    }
}

fn array(v: &Vector3<f64>) -> [f64; 3] {
    // `+ 0.0` turns the −0.0 of the axis change into 0.0 (tidier files).
    [v.x + 0.0, v.y + 0.0, v.z + 0.0]
}

/// The rotational inertia entries the motion pattern uses must be positive; those it does not
/// use may be zero in CASPR (a planar model lists only `Izz`): fill them so the tensor is
/// positive definite (they do not enter the pattern's dynamics). `None` if nothing to fill.
fn fill_unused_inertia(motion: Motion, i: &Matrix3<f64>, mass_kg: f64) -> Option<Matrix3<f64>> {
    if i.cholesky().is_some() {
        return None;
    }
    match motion {
        Motion::Planar3 if i[(1, 1)] > 0.0 => {
            let k = i[(1, 1)];
            Some(Matrix3::from_diagonal(&Vector3::new(k, k, k)))
        }
        Motion::Point3 | Motion::Planar2 => {
            let k = i.diagonal().max();
            let k = if k > 0.0 { k } else { mass_kg * 0.01 };
            Some(Matrix3::from_diagonal(&Vector3::new(k, k, k)))
        }
        _ => None,
    }
}

fn convert(
    bodies_file: &str,
    cables_file: &str,
    body: Body,
    set: String,
    raw: Vec<RawCable>,
    options: &CasprOptions,
) -> Result<CasprImport, ImportError> {
    let t = body.frame.matrix();
    let mut notes = vec![format!(
        "imported from CASPR: {bodies_file} (link `{}`, joint {}) and {cables_file} (cable set `{set}`)",
        body.name, body.joint
    )];
    let shift = body.parent_location_m;
    if shift != Vector3::zeros() {
        notes.push(format!(
            "anchors shifted by the joint's parent location −({}, {}, {}) m, so pose positions are CASPR's joint coordinates",
            shift.x, shift.y, shift.z
        ));
    }
    let mut gravity = None;
    match body.frame {
        Frame::Same => {}
        Frame::PlanarXy => {
            notes.push(
                "planar x–y model as 1R2T/2T in x–z: (x, y, z)_CASPR → (x, −z, y); CASPR's rotation θ about z is ry = −θ".into(),
            );
            match options.planar_gravity {
                PlanarGravity::OutOfPlane => {
                    gravity = Some(array(&(t * Vector3::new(0.0, 0.0, -9.81))));
                    notes.push("gravity normal to the plane of motion, as in CASPR (--planar-gravity out-of-plane)".into());
                }
                PlanarGravity::InPlane => notes.push(
                    "gravity along CASPR's −y (our −z): the robot stands in a vertical plane (--planar-gravity in-plane)".into(),
                ),
            }
        }
        Frame::PlanarYz => {
            notes.push("planar y–z model as 1R2T in x–z: (x, y, z)_CASPR → (y, −x, z)".into())
        }
    }
    let mut inertia = t * body.inertia * t.transpose();
    if let Some(filled) = fill_unused_inertia(body.motion, &inertia, body.mass_kg) {
        notes.push(format!(
            "inertia entries the {} pattern does not use were not positive in CASPR: set to {:.6e} kg·m²",
            body.motion.name(),
            filled[(0, 0)]
        ));
        inertia = filled;
    }
    let com = t * body.com_m;
    notes.push(format!(
        "cables: {} d = {} m (CASPR has no cable properties; --diameter-m, --material)",
        options.material.name(),
        options.diameter_m
    ));
    if raw.iter().any(|c| c.spring) {
        notes.push(
            "cable_linear_spring: K not mapped (the stretch follows the cable material)".into(),
        );
    }
    notes.push(
        "not mapped: trajectories, operational spaces, q_initial/q_min/q_max; CASPR's Euler-XYZ angles are not our roll-pitch-yaw".into(),
    );
    let raise = options.tension_min_n.unwrap_or(0.0);
    if raise > 0.0 && raw.iter().any(|c| c.force_min_n < raise) {
        notes.push(format!(
            "minimum tensions raised to {raise} N (--tension-min-n; CASPR's force_min below it)"
        ));
    }
    let cables: Vec<(CableSpec, String)> = raw
        .iter()
        .map(|c| {
            let b = if c.from_com {
                body.com_m + c.attachment_m
            } else {
                c.attachment_m
            };
            let spec = CableSpec {
                anchor_m: array(&(t * (c.anchor_m - shift))),
                attachment_m: array(&(t * b)),
                diameter_m: None,
                material: None,
                linear_density_kg_per_m: None,
                youngs_modulus_pa: None,
                tension_min_n: Some(c.force_min_n.max(raise)),
                tension_max_n: Some(c.force_max_n),
                pulley: None,
                length_offset_m: None,
            };
            (spec, c.name.clone())
        })
        .collect();
    // Bounds shared by every cable go to [cable].
    let same = |f: fn(&CableSpec) -> Option<f64>| {
        let first = cables.first().and_then(|c| f(&c.0));
        cables
            .iter()
            .all(|c| f(&c.0) == first)
            .then_some(first)
            .flatten()
    };
    let (tmin, tmax) = (same(|c| c.tension_min_n), same(|c| c.tension_max_n));
    let cables: Vec<CableSpec> = cables
        .into_iter()
        .map(|(mut c, _)| {
            if tmin.is_some() {
                c.tension_min_n = None;
            }
            if tmax.is_some() {
                c.tension_max_n = None;
            }
            c
        })
        .collect();
    let name = options
        .name
        .clone()
        .unwrap_or_else(|| default_name(bodies_file));
    let spec = RobotSpec {
        name,
        motion: body.motion.name().to_string(),
        gravity_m_s2: gravity,
        platform: PlatformSpec {
            mass_kg: body.mass_kg,
            com_m: array(&com),
            inertia_kg_m2: [
                inertia[(0, 0)],
                inertia[(1, 1)],
                inertia[(2, 2)],
                inertia[(0, 1)],
                inertia[(0, 2)],
                inertia[(1, 2)],
            ]
            .map(|v| v + 0.0),
        },
        cable: CableDefaultsSpec {
            diameter_m: Some(options.diameter_m),
            material: Some(options.material.name().to_string()),
            linear_density_kg_per_m: None,
            youngs_modulus_pa: None,
            tension_min_n: tmin,
            tension_max_n: tmax,
            pulley: None,
        },
        cables,
        winch: None,
    };
    Robot::from_spec(spec.clone(), bodies_file)?;
    Ok(CasprImport {
        spec,
        cable_set: set,
        notes,
    })
}

/// `IPAnema_1_bodies.xml` → `IPAnema_1`.
fn default_name(bodies_file: &str) -> String {
    let stem = Path::new(bodies_file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("caspr");
    stem.strip_suffix("_bodies").unwrap_or(stem).to_string()
}
