//! VTK export of a continuum-pole state for ParaView: the deformed mesh as a VTK XML
//! unstructured grid (`.vtu`, ASCII, one `VTK_HEXAHEDRON` = 12 per element) and a `.pvd` collection of
//! time steps. Pure Rust, no dependency. File format: Kitware, "VTK File Formats" (VTK User's Guide,
//! §"XML File Formats": `VTKFile type="UnstructuredGrid"` with `Points`, `Cells` (connectivity, offsets,
//! types), `PointData`, `CellData`; `type="Collection"` with `DataSet timestep= file=` for the `.pvd`).
//!
//! Contents of a `.vtu`:
//! * **Points**: current positions x = X + u (m); point data `displacement` (3, m).
//! * **Cell data** (per element, see [`super::fields`] for the definitions): `deformation_gradient`,
//!   `green_lagrange_strain`, `cauchy_stress` (Pa) as full 3×3 tensors (9 components, row-major, ParaView's
//!   tensor layout), `von_mises` (Pa), `axial_direction` (3), `axial_stretch`, `axial_strain` (ln λ),
//!   `axial_stress` (Pa) at the element centroid; `wall_axial_strain`, `wall_axial_stress`,
//!   `wall_von_mises`: the element's corner (wall surface) values of largest magnitude (signed for the
//!   axial ones); `s` the centroid's reference arc length from the base (m).
//! * **Field data** `TimeValue` (s), which ParaView uses as the time of the file.
//! * **Mirroring**: the half model (z ≥ 0, symmetry plane z = 0 = the vault plane) is written as the full
//!   tube by reflecting it across z = 0: the nodes off the plane get a mirror copy (z → −z, u_z → −u_z),
//!   each element a mirror cell with its node order reversed around the section (0 3 2 1 4 7 6 5) so that
//!   it keeps a positive volume, and its tensors reflected, T' = M T M with M = diag(1, 1, −1) (the xz, zx,
//!   yz, zy components change sign; axial_direction z → −z). The file says so in a comment after the XML
//!   declaration. A full-tube model is written as is.
//!
//! Numbers are written in Rust's shortest round-trip exponent form (`{:e}`), so reading a file back gives
//! the values bit for bit.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::fields::{ElementField, SolidFields};
use super::model::SolidModel;

/// VTK cell type of the linear hexahedron.
pub const VTK_HEXAHEDRON: u8 = 12;

/// Node order of a mirrored cell (reverses the section orientation, keeps the volume positive).
pub const MIRROR_ORDER: [usize; 8] = [0, 3, 2, 1, 4, 7, 6, 5];

/// Point layout of the written grid: the mesh nodes, then (half model, mirrored) one copy of each node off
/// the symmetry plane.
#[derive(Clone, Debug)]
pub struct VtuLayout {
    /// Number of points written.
    pub n_points: usize,
    /// Number of cells written.
    pub n_cells: usize,
    /// Whether the half model is mirrored.
    pub mirrored: bool,
    /// Point index of the mirror image of each mesh node (itself on the plane).
    pub mirror_of: Vec<usize>,
    /// Mesh node of each written point beyond the mesh nodes.
    pub mirror_src: Vec<usize>,
}

impl VtuLayout {
    /// Layout for model `m`; `mirror` is honoured only for a half model.
    pub fn new(m: &SolidModel, mirror: bool) -> Self {
        let nn = m.mesh.nodes.len();
        let ne = m.elems.len();
        let mirrored = mirror && m.mesh.params.half;
        let mut mirror_of: Vec<usize> = (0..nn).collect();
        let mut mirror_src = Vec::new();
        if mirrored {
            let mut on_plane = vec![false; nn];
            for &a in &m.mesh.sym_nodes {
                on_plane[a] = true;
            }
            for a in 0..nn {
                if !on_plane[a] {
                    mirror_of[a] = nn + mirror_src.len();
                    mirror_src.push(a);
                }
            }
        }
        VtuLayout {
            n_points: nn + mirror_src.len(),
            n_cells: if mirrored { 2 * ne } else { ne },
            mirrored,
            mirror_of,
            mirror_src,
        }
    }
}

/// Escape a string for an XML attribute value.
fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// Sign of tensor component (i, j) under the reflection z → −z.
#[inline]
fn refl(i: usize, j: usize) -> f64 {
    if (i == 2) != (j == 2) {
        -1.0
    } else {
        1.0
    }
}

/// Voigt (11, 22, 33, 12, 23, 13) → 3×3 row-major.
#[inline]
fn voigt_full(v: &[f64; 6]) -> [f64; 9] {
    [v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2]]
}

/// One cell data array: name, components, value extractor.
type CellArray = (&'static str, usize, fn(&ElementField, &mut [f64; 9]));

const CELL_ARRAYS: [CellArray; 12] = [
    ("deformation_gradient", 9, |c, o| {
        for i in 0..3 {
            for j in 0..3 {
                o[3 * i + j] = c.f[i][j];
            }
        }
    }),
    ("green_lagrange_strain", 9, |c, o| {
        *o = voigt_full(&c.green_lagrange)
    }),
    ("cauchy_stress", 9, |c, o| *o = voigt_full(&c.cauchy)),
    ("von_mises", 1, |c, o| o[0] = c.von_mises),
    ("axial_direction", 3, |c, o| {
        o[..3].copy_from_slice(&c.axial_dir)
    }),
    ("axial_stretch", 1, |c, o| o[0] = c.axial_stretch),
    ("axial_strain", 1, |c, o| o[0] = c.axial_strain),
    ("axial_stress", 1, |c, o| o[0] = c.axial_stress),
    ("wall_axial_strain", 1, |c, o| o[0] = c.wall_axial_strain),
    ("wall_axial_stress", 1, |c, o| o[0] = c.wall_axial_stress),
    ("wall_von_mises", 1, |c, o| o[0] = c.wall_von_mises),
    ("s", 1, |c, o| o[0] = c.s),
];

/// Names of the cell data arrays written, with their number of components.
pub fn cell_array_names() -> impl Iterator<Item = (&'static str, usize)> {
    CELL_ARRAYS.iter().map(|a| (a.0, a.1))
}

/// One frame of a `.vtu`: the state `u` of `model` with the element fields `cells` (from
/// [`SolidFields::evaluate`] at the same `u`) at `time` (the field data `TimeValue`), mirrored into the
/// full tube or not.
#[derive(Clone, Copy, Debug)]
pub struct VtuFrame<'a> {
    /// The solid.
    pub model: &'a SolidModel,
    /// Its unknowns.
    pub u: &'a [f64],
    /// One field record per element.
    pub cells: &'a [ElementField],
    /// Time (s).
    pub time: f64,
    /// Whether the half model is mirrored into the full tube.
    pub mirror: bool,
}

/// Write the `.vtu` of `frame` to `w`.
pub fn write_vtu<W: Write>(w: &mut W, frame: &VtuFrame) -> io::Result<()> {
    let VtuFrame {
        model: m,
        u,
        cells,
        time,
        mirror,
    } = *frame;
    assert_eq!(cells.len(), m.elems.len(), "one field record per element");
    let lay = VtuLayout::new(m, mirror);
    let nn = m.mesh.nodes.len();
    let ne = m.elems.len();
    let p = &m.mesh.params;
    let mut s = String::with_capacity(256 * lay.n_points + 1024 * lay.n_cells);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<!-- PoleVault continuum pole: deformed configuration at t = {time:e} s. Tube L = {} m, \
         R = {} m, t = {} m, mesh {} x {} x {} (around x wall x axial), Neo-Hookean E = {} Pa, mu = {} Pa, \
         kappa = {} Pa. {} Cell data at the element centroid (one-point element); wall_* = corner values \
         of largest magnitude; s = reference arc length from the base (m). -->",
        p.length,
        p.r_out,
        p.wall,
        p.n_circ,
        p.n_wall,
        p.n_axial,
        m.mat.e,
        m.mat.mu,
        m.mat.kappa,
        if lay.mirrored {
            format!(
                "Half model (z >= 0) MIRRORED across the symmetry plane z = 0 into the full tube for \
                 display: points {nn}..{} mirror points 0..{nn} off the plane (z and u_z negated), cells \
                 {ne}..{} mirror cells 0..{ne} (tensor xz and yz components negated).",
                lay.n_points,
                lay.n_cells
            )
        } else if p.half {
            "Half model (z >= 0, symmetry plane z = 0), not mirrored.".to_string()
        } else {
            "Full tube.".to_string()
        }
    );
    s.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n<UnstructuredGrid>\n",
    );
    let _ = writeln!(
        s,
        "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" \
         format=\"ascii\">{time:e}</DataArray>\n</FieldData>"
    );
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
        lay.n_points, lay.n_cells
    );
    // points and displacements
    let mut pos = Vec::with_capacity(lay.n_points);
    let mut dis = Vec::with_capacity(lay.n_points);
    for a in 0..nn {
        let d = m.displacement(u, a);
        let x = m.mesh.nodes[a];
        pos.push([x[0] + d[0], x[1] + d[1], x[2] + d[2]]);
        dis.push(d);
    }
    for &a in &lay.mirror_src {
        let (x, d) = (pos[a], dis[a]);
        pos.push([x[0], x[1], -x[2]]);
        dis.push([d[0], d[1], -d[2]]);
    }
    s.push_str(
        "<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for x in &pos {
        let _ = writeln!(s, "{:e} {:e} {:e}", x[0], x[1], x[2]);
    }
    s.push_str("</DataArray>\n</Points>\n");
    // cells
    s.push_str("<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for el in &m.elems {
        let n = el.nodes;
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} {} {}",
            n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7]
        );
    }
    if lay.mirrored {
        for el in &m.elems {
            let n = MIRROR_ORDER.map(|k| lay.mirror_of[el.nodes[k]]);
            let _ = writeln!(
                s,
                "{} {} {} {} {} {} {} {}",
                n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7]
            );
        }
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for c in 0..lay.n_cells {
        let _ = write!(
            s,
            "{}{}",
            8 * (c + 1),
            if c % 16 == 15 { '\n' } else { ' ' }
        );
    }
    s.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for c in 0..lay.n_cells {
        let _ = write!(
            s,
            "{VTK_HEXAHEDRON}{}",
            if c % 32 == 31 { '\n' } else { ' ' }
        );
    }
    s.push_str("\n</DataArray>\n</Cells>\n");
    // point data
    s.push_str(
        "<PointData Vectors=\"displacement\">\n<DataArray type=\"Float64\" Name=\"displacement\" \
         NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for d in &dis {
        let _ = writeln!(s, "{:e} {:e} {:e}", d[0], d[1], d[2]);
    }
    s.push_str("</DataArray>\n</PointData>\n");
    // cell data
    s.push_str(
        "<CellData Scalars=\"von_mises\" Tensors=\"cauchy_stress\" Vectors=\"axial_direction\">\n",
    );
    let mut buf = [0.0; 9];
    for (name, nc, get) in CELL_ARRAYS.iter() {
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{nc}\" format=\"ascii\">"
        );
        let passes = if lay.mirrored { 2 } else { 1 };
        for pass in 0..passes {
            for c in cells {
                get(c, &mut buf);
                if pass == 1 {
                    match nc {
                        9 => {
                            for i in 0..3 {
                                for j in 0..3 {
                                    buf[3 * i + j] *= refl(i, j);
                                }
                            }
                        }
                        3 => buf[2] = -buf[2],
                        _ => {}
                    }
                }
                for (k, v) in buf[..*nc].iter().enumerate() {
                    let _ = write!(s, "{v:e}{}", if k + 1 == *nc { '\n' } else { ' ' });
                }
            }
        }
        s.push_str("</DataArray>\n");
    }
    s.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    w.write_all(s.as_bytes())
}

/// Write a `.pvd` collection: one `DataSet` per (time, file), file names relative to the `.pvd`.
pub fn write_pvd<W: Write>(w: &mut W, steps: &[(f64, String)]) -> io::Result<()> {
    let mut s = String::with_capacity(128 + 96 * steps.len());
    s.push_str(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- PoleVault continuum pole: time series of \
         deformed meshes (.vtu), for ParaView -->\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, f) in steps {
        let _ = writeln!(
            s,
            "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(f)
        );
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    w.write_all(s.as_bytes())
}

/// A time series on disk: `dir/stem_NNNN.vtu` per step and `dir/stem.pvd`, rewritten after every step so
/// that it is always a complete collection.
#[derive(Clone, Debug)]
pub struct VtkSeries {
    dir: PathBuf,
    stem: String,
    mirror: bool,
    steps: Vec<(f64, String)>,
}

impl VtkSeries {
    /// A new series in `dir` (created if missing); `mirror` writes the half model as the full tube.
    pub fn new(dir: impl AsRef<Path>, stem: &str, mirror: bool) -> io::Result<Self> {
        std::fs::create_dir_all(dir.as_ref())?;
        Ok(VtkSeries {
            dir: dir.as_ref().to_path_buf(),
            stem: stem.to_string(),
            mirror,
            steps: Vec::new(),
        })
    }

    /// Path of the `.pvd`.
    pub fn pvd_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.stem))
    }

    /// The (time, file) entries written so far.
    pub fn steps(&self) -> &[(f64, String)] {
        &self.steps
    }

    /// Evaluate the fields of `u` into `fields`, write the next `.vtu` at time `t` and update the `.pvd`.
    /// Returns the `.vtu` path.
    pub fn write_step(
        &mut self,
        t: f64,
        m: &SolidModel,
        u: &[f64],
        fields: &mut SolidFields,
    ) -> io::Result<PathBuf> {
        fields
            .evaluate(m, u)
            .map_err(|e| io::Error::other(format!("field evaluation: {e:?}")))?;
        let name = format!("{}_{:04}.vtu", self.stem, self.steps.len());
        let path = self.dir.join(&name);
        let mut w = BufWriter::new(File::create(&path)?);
        let frame = VtuFrame {
            model: m,
            u,
            cells: &fields.cells,
            time: t,
            mirror: self.mirror,
        };
        write_vtu(&mut w, &frame)?;
        w.flush()?;
        self.steps.push((t, name));
        let mut w = BufWriter::new(File::create(self.pvd_path())?);
        write_pvd(&mut w, &self.steps)?;
        w.flush()?;
        Ok(path)
    }
}
