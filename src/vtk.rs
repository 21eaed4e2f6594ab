//! ParaView output: VTK XML PolyData (`.vtp`) with raw appended binary arrays, one file per
//! frame, and a `.pvd` collection that lists the frames with their times; plus a reader for both
//! (used by the tests, and handy for post-processing in Rust).
//!
//! Each frame holds the particles as points (z = 0) with one vertex cell each, and these point
//! arrays (SI units, tension-positive stresses):
//!
//! | array | components | unit |
//! |---|---|---|
//! | `displacement` | 3 | m (x − x0) |
//! | `velocity` | 3 | m/s |
//! | `density` | 1 | kg/m³ |
//! | `pressure` | 1 | Pa (compression-positive) |
//! | `stress` | 6 | Pa, total σ as VTK's symmetric tensor (xx, yy, zz, xy, yz, xz) |
//! | `sigma_1`, `sigma_2`, `sigma_3` | 1 | Pa, in-plane major, in-plane minor, out-of-plane σ_zz |
//! | `failure_mode` | 1 (Int32) | 0 intact, 1 tensile, 2 shear, 3 pre-existing |
//! | `failure_time` | 1 | s; −1 for particles that have not failed |
//! | `damage` | 1 | crack-band damage D ∈ \[0, 1\] ([`crate::damage`]); without a band 1 for failed particles, else 0 |
//! | `crack_id` | 1 (Int32) | the crack ([`crate::cracks`], ≥ 3 connected failed particles) it belongs to at this frame, numbered by first failure; −1 none |
//! | `material` | 1 (Int32) | material id |
//!
//! Every file is written atomically ([`crate::files::write_atomic`]): a crash leaves the
//! previous complete file (or none), never a truncated one, and the `.pvd` is rewritten after
//! each frame so it only ever lists complete frames.
//!
//! "Raw appended" data follows a `_` inside `<AppendedData>`; it is what ParaView reads fastest,
//! but it makes the file as a whole not well-formed XML (the header before it is).

use crate::failure::FailureMode;
use crate::simulation::SimulationView;
use std::path::Path;

/// A named point array.
#[derive(Clone, Debug, PartialEq)]
pub enum Array {
    /// Float64 components, interleaved.
    F64 {
        /// Name.
        name: String,
        /// Components per point.
        components: usize,
        /// Values, `points × components`.
        values: Vec<f64>,
    },
    /// Int32 values.
    I32 {
        /// Name.
        name: String,
        /// Values, one per point.
        values: Vec<i32>,
    },
}

impl Array {
    /// The array's name.
    pub fn name(&self) -> &str {
        match self {
            Array::F64 { name, .. } | Array::I32 { name, .. } => name,
        }
    }
}

/// One PolyData frame: points (x, y, z) and point arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Point coordinates, 3 per point.
    pub points: Vec<f64>,
    /// Point data.
    pub arrays: Vec<Array>,
}

impl Frame {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len() / 3
    }
    /// `true` without points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// The array called `name`.
    pub fn array(&self, name: &str) -> Option<&Array> {
        self.arrays.iter().find(|a| a.name() == name)
    }

    /// The frame of a simulation's current state (the arrays of the module table).
    pub fn of(sim: &dyn SimulationView) -> Self {
        let n = sim.len();
        let xyz = |v: &mut Vec<f64>, p: crate::Vector| v.extend([p.x, p.y, 0.0]);
        let mut points = Vec::with_capacity(3 * n);
        let mut disp = Vec::with_capacity(3 * n);
        let mut vel = Vec::with_capacity(3 * n);
        let (x, x0, v) = (sim.positions(), sim.initial_positions(), sim.velocities());
        for i in 0..n {
            xyz(&mut points, x[i]);
            xyz(&mut disp, x[i] - x0[i]);
            xyz(&mut vel, v[i]);
        }
        let mut stress = Vec::with_capacity(6 * n);
        let (mut s1, mut s2, mut s3) = (Vec::new(), Vec::new(), Vec::new());
        let mut pressure = Vec::with_capacity(n);
        for i in 0..n {
            let s = sim.stress(i);
            stress.extend([s.xx, s.yy, s.zz, s.xy, 0.0, 0.0]);
            let p = s.principal();
            s1.push(p.major);
            s2.push(p.minor);
            s3.push(p.out_of_plane);
            pressure.push(sim.pressure(i));
        }
        let modes: Vec<i32> = match sim.failure_modes() {
            Some(m) => m.iter().map(|&m| m as i32).collect(),
            None => vec![FailureMode::Intact as i32; n],
        };
        let times: Vec<f64> = match (sim.failure_modes(), sim.failure_times()) {
            (Some(m), Some(t)) => m
                .iter()
                .zip(t)
                .map(|(m, &t)| if m.is_failed() { t } else { -1.0 })
                .collect(),
            _ => vec![-1.0; n],
        };
        let damage: Vec<f64> = match (sim.damage(), sim.failure_modes()) {
            (Some(d), _) => d.to_vec(),
            (None, Some(m)) => m.iter().map(|m| 1.0 - m.xi()).collect(),
            (None, None) => vec![0.0; n],
        };
        let crack_id = crate::cracks::FailureMap::of(sim).map_or_else(
            || vec![-1; n],
            |m| crate::cracks::crack_ids(&m, &crate::cracks::CrackOptions::default()),
        );
        let f = |name: &str, components, values| Array::F64 {
            name: name.into(),
            components,
            values,
        };
        Frame {
            points,
            arrays: vec![
                f("displacement", 3, disp),
                f("velocity", 3, vel),
                f("density", 1, sim.densities().to_vec()),
                f("pressure", 1, pressure),
                f("stress", 6, stress),
                f("sigma_1", 1, s1),
                f("sigma_2", 1, s2),
                f("sigma_3", 1, s3),
                Array::I32 {
                    name: "failure_mode".into(),
                    values: modes,
                },
                f("failure_time", 1, times),
                f("damage", 1, damage),
                Array::I32 {
                    name: "crack_id".into(),
                    values: crack_id,
                },
                Array::I32 {
                    name: "material".into(),
                    values: sim.material_ids().iter().map(|&m| m as i32).collect(),
                },
            ],
        }
    }

    /// The `.vtp` file's bytes.
    pub fn to_vtp(&self) -> Vec<u8> {
        let n = self.len();
        let mut xml = String::new();
        let mut data: Vec<u8> = Vec::new();
        let mut array = |xml: &mut String, ty: &str, name: &str, comps: usize, bytes: &[u8]| {
            xml.push_str(&format!(
                "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"appended\" offset=\"{}\"/>\n",
                data.len()
            ));
            data.extend((bytes.len() as u64).to_le_bytes());
            data.extend_from_slice(bytes);
        };
        let f64s = |v: &[f64]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        xml.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n");
        xml.push_str(&format!(
            "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <PointData Scalars=\"failure_mode\">\n"
        ));
        for a in &self.arrays {
            match a {
                Array::F64 {
                    name,
                    components,
                    values,
                } => array(&mut xml, "Float64", name, *components, &f64s(values)),
                Array::I32 { name, values } => {
                    let b: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
                    array(&mut xml, "Int32", name, 1, &b)
                }
            }
        }
        xml.push_str("      </PointData>\n      <Points>\n");
        array(&mut xml, "Float64", "position", 3, &f64s(&self.points));
        xml.push_str("      </Points>\n      <Verts>\n");
        let conn: Vec<u8> = (0..n as i64).flat_map(|i| i.to_le_bytes()).collect();
        let offs: Vec<u8> = (1..=n as i64).flat_map(|i| i.to_le_bytes()).collect();
        array(&mut xml, "Int64", "connectivity", 1, &conn);
        array(&mut xml, "Int64", "offsets", 1, &offs);
        xml.push_str(
            "      </Verts>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _",
        );
        let mut out = xml.into_bytes();
        out.extend(data);
        out.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
        out
    }

    /// Write the frame atomically.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        crate::files::write_atomic(path, &self.to_vtp())
    }

    /// Read a `.vtp` written by [`Frame::to_vtp`] (raw appended Float64/Int32/Int64 arrays with
    /// UInt64 headers). The header is checked element by element; a truncated or inconsistent
    /// file is an [`std::io::ErrorKind::InvalidData`] error.
    pub fn read(path: &Path) -> std::io::Result<Self> {
        Self::from_vtp(&std::fs::read(path)?)
    }

    /// Parse the bytes of a `.vtp` (see [`Frame::read`]).
    pub fn from_vtp(bytes: &[u8]) -> std::io::Result<Self> {
        let invalid = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidData, m);
        let marker = b"<AppendedData encoding=\"raw\">";
        let at = find(bytes, marker).ok_or_else(|| invalid("no raw <AppendedData>".into()))?;
        let head = std::str::from_utf8(&bytes[..at]).map_err(|e| invalid(e.to_string()))?;
        let rest = &bytes[at + marker.len()..];
        let us = rest
            .iter()
            .position(|&b| b == b'_')
            .ok_or_else(|| invalid("no '_' before the appended data".into()))?;
        let data = &rest[us + 1..];
        let n: usize = attr(head, "<Piece", "NumberOfPoints")
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| invalid("no NumberOfPoints".into()))?;
        let mut frame = Frame::default();
        let mut section = "";
        for line in head.lines() {
            let l = line.trim();
            for s in ["<PointData", "<Points", "<Verts"] {
                if l.starts_with(s) {
                    section = s;
                }
            }
            if !l.starts_with("<DataArray") {
                continue;
            }
            let get = |k: &str| attr(l, "<DataArray", k);
            let name = get("Name").ok_or_else(|| invalid(format!("unnamed array: {l}")))?;
            let ty = get("type").ok_or_else(|| invalid(format!("untyped array {name}")))?;
            let comps: usize = get("NumberOfComponents")
                .and_then(|v| v.parse().ok())
                .unwrap_or(1);
            let offset: usize = get("offset")
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| invalid(format!("array {name} has no offset")))?;
            let len_at = data
                .get(offset..offset + 8)
                .ok_or_else(|| invalid(format!("array {name}: offset past the end")))?;
            let len = u64::from_le_bytes(len_at.try_into().expect("8 bytes")) as usize;
            let body = data
                .get(offset + 8..offset + 8 + len)
                .ok_or_else(|| invalid(format!("array {name}: truncated")))?;
            let width = match ty.as_str() {
                "Float64" | "Int64" => 8,
                "Int32" => 4,
                t => return Err(invalid(format!("array {name}: unsupported type {t}"))),
            };
            let expect = if section == "<Verts" { n } else { n * comps };
            if len != expect * width {
                return Err(invalid(format!(
                    "array {name}: {len} bytes, expected {}",
                    expect * width
                )));
            }
            let f64s = || -> Vec<f64> {
                body.chunks_exact(8)
                    .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
                    .collect()
            };
            match (section, ty.as_str()) {
                ("<Points", _) => frame.points = f64s(),
                ("<PointData", "Float64") => frame.arrays.push(Array::F64 {
                    name,
                    components: comps,
                    values: f64s(),
                }),
                ("<PointData", "Int32") => frame.arrays.push(Array::I32 {
                    name,
                    values: body
                        .chunks_exact(4)
                        .map(|c| i32::from_le_bytes(c.try_into().expect("4 bytes")))
                        .collect(),
                }),
                _ => {}
            }
        }
        if frame.points.len() != 3 * n {
            return Err(invalid("no Points array".into()));
        }
        Ok(frame)
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// Value of attribute `key` in the first element starting with `element` in `text`.
fn attr(text: &str, element: &str, key: &str) -> Option<String> {
    let start = text.find(element)?;
    let tag = &text[start..start + text[start..].find('>')?];
    let pat = format!(" {key}=\"");
    let k = tag.find(&pat)? + pat.len();
    Some(tag[k..k + tag[k..].find('"')?].to_string())
}

/// A ParaView collection: (time, file relative to the .pvd) per frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Collection {
    /// Frames in time order.
    pub frames: Vec<(f64, String)>,
}

impl Collection {
    /// The `.pvd` text.
    pub fn to_pvd(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.frames {
            s.push_str(&format!(
                "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                xml_escape(f)
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }
    /// Write atomically.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        crate::files::write_atomic(path, self.to_pvd().as_bytes())
    }
    /// Read a `.pvd` written by [`Collection::write`].
    pub fn read(path: &Path) -> std::io::Result<Self> {
        Self::from_pvd(&std::fs::read_to_string(path)?)
    }
    /// Parse the text of a `.pvd` written by [`Collection::write`].
    pub fn from_pvd(text: &str) -> std::io::Result<Self> {
        let mut c = Collection::default();
        for l in text.lines().filter(|l| l.trim().starts_with("<DataSet")) {
            let t = attr(l, "<DataSet", "timestep").and_then(|v| v.parse().ok());
            let f = attr(l, "<DataSet", "file");
            match (t, f) {
                (Some(t), Some(f)) => c.frames.push((t, f)),
                _ => {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        format!("bad DataSet line: {l}"),
                    ));
                }
            }
        }
        Ok(c)
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vtp_round_trips_and_detects_truncation() {
        let f = Frame {
            points: vec![0.0, 1.0, 0.0, 2.0, 3.0, 0.0],
            arrays: vec![
                Array::F64 {
                    name: "density".into(),
                    components: 1,
                    values: vec![2600.0, f64::MIN_POSITIVE],
                },
                Array::I32 {
                    name: "failure_mode".into(),
                    values: vec![0, 2],
                },
            ],
        };
        let bytes = f.to_vtp();
        assert_eq!(Frame::from_vtp(&bytes).unwrap(), f);
        let cut = &bytes[..bytes.len() - 40];
        assert!(Frame::from_vtp(cut).is_err());
    }
}
