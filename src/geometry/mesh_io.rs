//! Panel meshes from files: WAMIT GDF, NEMOH (both its `.dat` input and the mesher's
//! point-list output) and STL (binary or ASCII, read by the `stl_io` crate).
//!
//! ```no_run
//! use wecstudy::geometry::mesh_io;
//! # fn main() -> wecstudy::Result<()> {
//! let float = mesh_io::read("../shared/data/wamit/rm3/float.gdf")?; // by extension
//! // A WAMIT body's GDF is in body coordinates: put its origin at XBODY, ZBODY of the .out,
//! // and drop the interior lid (IRR = 1) lying in the waterplane.
//! let (hull, lid) = float.translated([0.0, 0.0, -0.72]).without_waterplane_panels(1e-6);
//! println!("{} panels, {lid} lid panels, V = {:.1} m³", hull.n_panels(), hull.volume());
//! # Ok(()) }
//! ```
//!
//! - GDF: a title line; `ULEN GRAV`; `ISX ISY`; `NPAN`; then 4 vertices (12 numbers, free
//!   format over any lines) per panel, counter-clockwise seen from the fluid. ISX = 1 means
//!   the file holds the half x ≥ 0 of a body symmetric about x = 0, ISY = 1 the same for
//!   y = 0: the mesh is mirrored to the whole body. Coordinates are dimensional (ULEN only
//!   scales WAMIT's outputs), so they are not scaled.
//! - NEMOH `.dat` (the mesh `Nemoh.cal` names): `2 ISYM` (ISYM = 1: half of a body
//!   symmetric about the xOz plane, y = 0, mirrored here), vertices `id x y z` ending with a
//!   line `0 0. 0. 0.`, panels of 4 vertex ids ending with `0 0 0 0`.
//! - NEMOH point list (the mesher's `Mesh/<name>`): the numbers of vertices and of panels,
//!   then `x y z` per vertex and 4 1-based ids per panel. It does not say whether it is half
//!   a body: the caller says ([`read_nemoh`]).
//! - STL: triangles, their vertex order taken as the orientation (outward by the format's
//!   rule); the stored facet normals are not used.
//!
//! Errors name the file and, for text formats, the line.

use std::path::Path;

use super::mesh::{Mesh, Point};
use crate::{Error, Result};

/// Reads a mesh by its extension: `.gdf` (WAMIT), `.stl`, `.dat` (NEMOH, whose header
/// states its symmetry).
pub fn read(path: &str) -> Result<Mesh> {
    let ext = Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("gdf") => read_gdf(path),
        Some("stl") => read_stl(path),
        Some("dat") => read_nemoh(path, None),
        _ => Err(Error::file(
            path,
            "unknown kind of mesh: expected a WAMIT .gdf, an .stl or a NEMOH .dat",
        )),
    }
}

/// The whitespace-separated tokens of `text` from line `from` (0-based) on, each with its
/// 1-based line number.
fn tokens(text: &str, from: usize) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .skip(from)
        .flat_map(|(i, l)| l.split_whitespace().map(move |t| (i + 1, t)))
}

fn read_text(path: &str) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::file(path, format!("cannot read: {e}")))
}

fn number<T: std::str::FromStr>(tok: &str, file: &str, line: usize, what: &str) -> Result<T> {
    tok.parse()
        .map_err(|_| Error::parse(file, line, format!("{what}: `{tok}` is not a number")))
}

fn float(tok: &str, file: &str, line: usize, what: &str) -> Result<f64> {
    // Fortran writes exponents as D as well as E.
    let v: f64 = number(&tok.replace(['D', 'd'], "E"), file, line, what)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::parse(
            file,
            line,
            format!("{what}: `{tok}` is not finite"),
        ))
    }
}

/// Reads a WAMIT GDF file (module docs), mirrored per its ISX/ISY flags.
pub fn read_gdf(path: &str) -> Result<Mesh> {
    parse_gdf(path, &read_text(path)?)
}

fn parse_gdf(file: &str, text: &str) -> Result<Mesh> {
    let lines: Vec<&str> = text.lines().collect();
    let header = |i: usize, n: usize, what: &str| -> Result<Vec<&str>> {
        let t: Vec<&str> = lines
            .get(i)
            .map_or(vec![], |l| l.split_whitespace().collect());
        if t.len() < n {
            return Err(Error::parse(
                file,
                i + 1,
                format!("expected {what} (line {} of a GDF file)", i + 1),
            ));
        }
        Ok(t)
    };
    header(0, 0, "a title")?;
    let ug = header(1, 2, "`ULEN GRAV`")?;
    float(ug[0], file, 2, "ULEN")?;
    float(ug[1], file, 2, "GRAV")?;
    let s = header(2, 2, "`ISX ISY`")?;
    let isx: i64 = number(s[0], file, 3, "ISX")?;
    let isy: i64 = number(s[1], file, 3, "ISY")?;
    for (v, name) in [(isx, "ISX"), (isy, "ISY")] {
        if v != 0 && v != 1 {
            return Err(Error::parse(
                file,
                3,
                format!("{name} = {v}: expected 0 or 1"),
            ));
        }
    }
    let np = header(3, 1, "`NPAN`")?;
    let npan: usize = number(np[0], file, 4, "NPAN")?;
    if npan == 0 {
        return Err(Error::parse(file, 4, "NPAN = 0: no panels"));
    }
    let mut vertices: Vec<Point> = Vec::with_capacity(4 * npan);
    let mut toks = tokens(text, 4);
    let mut last_line = 4;
    for p in 0..npan {
        for _ in 0..4 {
            let mut v = [0.0; 3];
            for c in &mut v {
                let (line, tok) = toks.next().ok_or_else(|| {
                    Error::parse(
                        file,
                        last_line,
                        format!("the file ends in panel {} of NPAN = {npan}", p + 1),
                    )
                })?;
                last_line = line;
                *c = float(tok, file, line, &format!("panel {}", p + 1))?;
            }
            vertices.push(v);
        }
    }
    if let Some((line, tok)) = toks.next() {
        return Err(Error::parse(
            file,
            line,
            format!("`{tok}` after the {npan} panels NPAN announces"),
        ));
    }
    let panels: Vec<Vec<usize>> = (0..npan).map(|p| (4 * p..4 * p + 4).collect()).collect();
    let mut mesh = Mesh::new(vertices, &panels).map_err(|e| Error::file(file, e))?;
    if isx == 1 {
        mesh = mesh.with_mirror(0);
    }
    if isy == 1 {
        mesh = mesh.with_mirror(1);
    }
    Ok(mesh)
}

/// Reads a NEMOH mesh: the `.dat` format (whose header states its symmetry about y = 0) or
/// the mesher's point list (which does not). `half`: whether the file holds half a body
/// symmetric about y = 0 (then mirrored); required for a point list, and when given for a
/// `.dat` it must agree with its header.
pub fn read_nemoh(path: &str, half: Option<bool>) -> Result<Mesh> {
    parse_nemoh(path, &read_text(path)?, half)
}

fn parse_nemoh(file: &str, text: &str, half: Option<bool>) -> Result<Mesh> {
    let first: Vec<&str> = text
        .lines()
        .next()
        .map_or(vec![], |l| l.split_whitespace().collect());
    let second_len = text
        .lines()
        .nth(1)
        .map_or(0, |l| l.split_whitespace().count());
    match (first.len(), second_len) {
        (2, 4) => parse_nemoh_dat(file, text, half),
        (1 | 2, _) => {
            let Some(half) = half else {
                return Err(Error::file(
                    file,
                    "a NEMOH point-list mesh does not state its symmetry: say whether it is half of a body symmetric about y = 0",
                ));
            };
            parse_nemoh_points(file, text, half)
        }
        _ => Err(Error::parse(
            file,
            1,
            "expected a NEMOH mesh: `2 0` or `2 1` (then `id x y z` lines), or the numbers of vertices and panels",
        )),
    }
}

fn parse_nemoh_dat(file: &str, text: &str, half: Option<bool>) -> Result<Mesh> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let (_, head) = lines
        .next()
        .ok_or_else(|| Error::parse(file, 1, "empty file"))?;
    let h: Vec<&str> = head.split_whitespace().collect();
    let isym: i64 = number(h[1], file, 1, "the symmetry flag")?;
    if isym != 0 && isym != 1 {
        return Err(Error::parse(
            file,
            1,
            format!("symmetry flag {isym}: expected 0 or 1"),
        ));
    }
    if let Some(want) = half
        && want != (isym == 1)
    {
        return Err(Error::parse(
            file,
            1,
            format!("the header says symmetry {isym}, the caller said half = {want}"),
        ));
    }
    // Vertices `id x y z` until `0 …`; ids may be in any order.
    let mut ids: Vec<(usize, Point)> = Vec::new();
    let mut last = 1;
    loop {
        let (line, l) = lines.next().ok_or_else(|| {
            Error::parse(
                file,
                last,
                "the file ends in the vertex list (no `0 0. 0. 0.` line)",
            )
        })?;
        last = line;
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.is_empty() {
            continue;
        }
        if t.len() != 4 {
            return Err(Error::parse(
                file,
                line,
                format!("expected `id x y z`, found {} values", t.len()),
            ));
        }
        let id: usize = number(t[0], file, line, "the vertex id")?;
        if id == 0 {
            break;
        }
        let v = [
            float(t[1], file, line, "x")?,
            float(t[2], file, line, "y")?,
            float(t[3], file, line, "z")?,
        ];
        ids.push((id, v));
    }
    let max_id = ids.iter().map(|p| p.0).max().unwrap_or(0);
    let mut slot = vec![usize::MAX; max_id + 1];
    for (k, &(id, _)) in ids.iter().enumerate() {
        slot[id] = k;
    }
    let vertices: Vec<Point> = ids.iter().map(|p| p.1).collect();
    let mut panels = Vec::new();
    loop {
        let (line, l) = lines.next().ok_or_else(|| {
            Error::parse(
                file,
                last,
                "the file ends in the panel list (no `0 0 0 0` line)",
            )
        })?;
        last = line;
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.is_empty() {
            continue;
        }
        if t.len() != 4 {
            return Err(Error::parse(
                file,
                line,
                format!("expected 4 vertex ids, found {} values", t.len()),
            ));
        }
        let p: Vec<usize> = t
            .iter()
            .map(|s| number::<usize>(s, file, line, "a vertex id"))
            .collect::<Result<_>>()?;
        if p.iter().all(|&i| i == 0) {
            break;
        }
        let mut panel = Vec::with_capacity(4);
        for &i in &p {
            match slot.get(i) {
                Some(&k) if k != usize::MAX => panel.push(k),
                _ => {
                    return Err(Error::parse(
                        file,
                        line,
                        format!("vertex id {i} is not in the vertex list"),
                    ));
                }
            }
        }
        panels.push(panel);
    }
    let mesh = Mesh::new(vertices, &panels).map_err(|e| Error::file(file, e))?;
    Ok(if isym == 1 { mesh.with_mirror(1) } else { mesh })
}

fn parse_nemoh_points(file: &str, text: &str, half: bool) -> Result<Mesh> {
    let mut toks = tokens(text, 0);
    let mut last = 1;
    let mut next = |what: &str| -> Result<(usize, &str)> {
        let r = toks
            .next()
            .ok_or_else(|| Error::parse(file, last, format!("the file ends before {what}")))?;
        last = r.0;
        Ok(r)
    };
    let (l, t) = next("the number of vertices")?;
    let nv: usize = number(t, file, l, "the number of vertices")?;
    let (l, t) = next("the number of panels")?;
    let np: usize = number(t, file, l, "the number of panels")?;
    let mut vertices = Vec::with_capacity(nv);
    for i in 0..nv {
        let mut v = [0.0; 3];
        for c in &mut v {
            let (l, t) = next(&format!("vertex {} of {nv}", i + 1))?;
            *c = float(t, file, l, &format!("vertex {}", i + 1))?;
        }
        vertices.push(v);
    }
    let mut panels = Vec::with_capacity(np);
    for p in 0..np {
        let mut ids = Vec::with_capacity(4);
        for _ in 0..4 {
            let (l, t) = next(&format!("panel {} of {np}", p + 1))?;
            let i: usize = number(t, file, l, &format!("panel {}", p + 1))?;
            if i == 0 || i > nv {
                return Err(Error::parse(
                    file,
                    l,
                    format!("panel {} names vertex {i} of {nv}", p + 1),
                ));
            }
            ids.push(i - 1);
        }
        panels.push(ids);
    }
    let mesh = Mesh::new(vertices, &panels).map_err(|e| Error::file(file, e))?;
    Ok(if half { mesh.with_mirror(1) } else { mesh })
}

/// Reads an STL file, binary or ASCII (module docs).
pub fn read_stl(path: &str) -> Result<Mesh> {
    let mut f =
        std::fs::File::open(path).map_err(|e| Error::file(path, format!("cannot read: {e}")))?;
    let stl = stl_io::read_stl(&mut f)
        .map_err(|e| Error::file(path, format!("not a readable STL file: {e}")))?;
    let vertices: Vec<Point> = stl
        .vertices
        .iter()
        .map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])])
        .collect();
    let panels: Vec<Vec<usize>> = stl.faces.iter().map(|f| f.vertices.to_vec()).collect();
    if panels.is_empty() {
        return Err(Error::file(path, "no triangles"));
    }
    Mesh::new(vertices, &panels).map_err(|e| Error::file(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube [0, 1]³ − (0, 0, 1) (top at the waterline), 6 outward quads, as GDF text.
    fn cube_gdf(isx: u8, isy: u8, extra: &str) -> String {
        let q = [
            "0 0 -1  0 1 -1  1 1 -1  1 0 -1",
            "0 0 0  1 0 0  1 1 0  0 1 0",
            "0 0 -1  1 0 -1  1 0 0  0 0 0",
            "0 1 -1  0 1 0  1 1 0  1 1 -1",
            "0 0 -1  0 0 0  0 1 0  0 1 -1",
            "1 0 -1  1 1 -1  1 1 0\n 1 0 0",
        ];
        format!(
            "cube\n1 9.81 ULEN GRAV\n{isx} {isy} ISX ISY\n6\n{}\n{extra}",
            q.join("\n")
        )
    }

    #[test]
    fn gdf_cube_has_unit_volume_and_waterplane() {
        let m = parse_gdf("cube.gdf", &cube_gdf(0, 0, "")).unwrap();
        // Its deck lies in z = 0, so it is not below the waterline: closed or without it (a
        // wetted-surface mesh), the same volume and waterplane.
        let (open, lid) = m.without_waterplane_panels(1e-9);
        assert_eq!(lid, 1);
        for h in [m.hydrostatics(), open.hydrostatics()] {
            assert!((h.volume - 1.0).abs() < 1e-14 && (h.waterplane_area - 1.0).abs() < 1e-14);
            assert!((h.centre_of_buoyancy[2] + 0.5).abs() < 1e-14);
        }
    }

    #[test]
    fn gdf_symmetry_flags_mirror_the_half_body() {
        let m = parse_gdf("cube.gdf", &cube_gdf(1, 1, "")).unwrap();
        assert_eq!(m.n_panels(), 24);
        assert!((m.volume() - 4.0).abs() < 1e-13);
        assert!((m.enclosed_volume() - 4.0).abs() < 1e-13);
    }

    #[test]
    fn gdf_errors_name_the_file_and_line() {
        let text = cube_gdf(0, 0, "").replace("1 1 0  0 1 0", "1 1 x  0 1 0");
        let e = parse_gdf("c.gdf", &text).unwrap_err().to_string();
        assert!(e.starts_with("c.gdf:6:") && e.contains("panel 2"), "{e}");
        let text = cube_gdf(0, 0, "").replace("\n6\n", "\n7\n");
        let e = parse_gdf("c.gdf", &text).unwrap_err().to_string();
        assert!(e.contains("ends in panel 7"), "{e}");
        let e = parse_gdf("c.gdf", &cube_gdf(0, 0, "1 2"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.gdf:12:"), "{e}");
        let e = parse_gdf("c.gdf", &cube_gdf(2, 0, ""))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.gdf:3:") && e.contains("ISX"), "{e}");
    }

    const NEMOH_HALF_CUBE: &str = "2 1
1 0. 0. -1.
2 1. 0. -1.
3 1. 1. -1.
4 0. 1. -1.
5 0. 0. 0.
6 1. 0. 0.
7 1. 1. 0.
8 0. 1. 0.
0 0. 0. 0.
1 4 3 2
1 2 6 5
4 8 7 3
1 5 8 4
2 3 7 6
0 0 0 0
";

    #[test]
    fn nemoh_dat_with_symmetry_is_mirrored_about_y_zero() {
        // The box y ∈ [0, 1] open at its top z = 0; its face on the symmetry plane y = 0 is
        // mirrored into an opposite copy (an internal wall whose two sides cancel).
        let m = parse_nemoh("box.dat", NEMOH_HALF_CUBE, None).unwrap();
        assert_eq!(m.n_panels(), 10);
        let h = m.hydrostatics();
        assert!((h.volume - 2.0).abs() < 1e-14, "{h:?}");
        assert!((h.waterplane_area - 2.0).abs() < 1e-14, "{h:?}");
        let e = parse_nemoh("box.dat", NEMOH_HALF_CUBE, Some(false)).unwrap_err();
        assert!(e.to_string().starts_with("box.dat:1:"), "{e}");
        let bad = NEMOH_HALF_CUBE.replace("4 8 7 3", "4 8 9 3");
        let e = parse_nemoh("box.dat", &bad, None).unwrap_err().to_string();
        assert!(e.starts_with("box.dat:13:") && e.contains("9"), "{e}");
        let cut = &NEMOH_HALF_CUBE[..NEMOH_HALF_CUBE.find("0 0 0 0").unwrap()];
        let e = parse_nemoh("box.dat", cut, None).unwrap_err().to_string();
        assert!(e.contains("no `0 0 0 0` line"), "{e}");
    }

    #[test]
    fn stl_binary_and_ascii_read_to_the_same_closed_volume() {
        // The unit cube below the waterline as 12 triangles (outward, counter-clockwise).
        let v = |x: f32, y: f32, z: f32| stl_io::Vector::new([x, y, z - 1.0]);
        let quads = [
            [(0., 0., 0.), (0., 1., 0.), (1., 1., 0.), (1., 0., 0.)],
            [(0., 0., 1.), (1., 0., 1.), (1., 1., 1.), (0., 1., 1.)],
            [(0., 0., 0.), (1., 0., 0.), (1., 0., 1.), (0., 0., 1.)],
            [(0., 1., 0.), (0., 1., 1.), (1., 1., 1.), (1., 1., 0.)],
            [(0., 0., 0.), (0., 0., 1.), (0., 1., 1.), (0., 1., 0.)],
            [(1., 0., 0.), (1., 1., 0.), (1., 1., 1.), (1., 0., 1.)],
        ];
        let mut tris = Vec::new();
        for q in quads {
            let p: Vec<stl_io::Vertex> = q.iter().map(|&(x, y, z)| v(x, y, z)).collect();
            for (a, b, c) in [(0, 1, 2), (0, 2, 3)] {
                tris.push(stl_io::Triangle {
                    normal: stl_io::Vector::new([0.0, 0.0, 0.0]),
                    vertices: [p[a], p[b], p[c]],
                });
            }
        }
        let dir = std::env::temp_dir().join(format!("wecstudy-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bin = dir.join("cube.stl");
        let mut f = std::fs::File::create(&bin).unwrap();
        stl_io::write_stl(&mut f, tris.iter()).unwrap();
        drop(f);
        let m = read(bin.to_str().unwrap()).unwrap();
        assert_eq!(m.n_panels(), 12);
        assert!((m.volume() - 1.0).abs() < 1e-12 && (m.enclosed_volume() - 1.0).abs() < 1e-12);
        // ASCII: one tetrahedron, volume 1/6, fully below z = 0.
        let ascii = dir.join("tet.stl");
        let facet = |a: &str, b: &str, c: &str| {
            format!(
                "facet normal 0 0 0\nouter loop\nvertex {a}\nvertex {b}\nvertex {c}\nendloop\nendfacet\n"
            )
        };
        let (o, x, y, z) = ("0 0 -2", "1 0 -2", "0 1 -2", "0 0 -1");
        let text = format!(
            "solid tet\n{}{}{}{}endsolid tet\n",
            facet(o, y, x),
            facet(o, x, z),
            facet(o, z, y),
            facet(x, y, z)
        );
        std::fs::write(&ascii, text).unwrap();
        let m = read_stl(ascii.to_str().unwrap()).unwrap();
        assert!((m.volume() - 1.0 / 6.0).abs() < 1e-12, "{}", m.volume());
        let junk = dir.join("junk.stl");
        std::fs::write(
            &junk,
            "solid x\nfacet normal 0 0 0\nouter loop\nvertex 1 2\n",
        )
        .unwrap();
        let e = read_stl(junk.to_str().unwrap()).unwrap_err().to_string();
        assert!(e.starts_with(junk.to_str().unwrap()), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn nemoh_point_list_needs_its_symmetry_stated() {
        let text = "8\n5\n0 0 -1\n1 0 -1\n1 1 -1\n0 1 -1\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n\
                    1 4 3 2\n1 2 6 5\n4 8 7 3\n1 5 8 4\n2 3 7 6\n";
        let e = parse_nemoh("coer", text, None).unwrap_err().to_string();
        assert!(e.contains("symmetry"), "{e}");
        let half = parse_nemoh("coer", text, Some(false)).unwrap();
        assert!((half.volume() - 1.0).abs() < 1e-14);
        let whole = parse_nemoh("coer", text, Some(true)).unwrap();
        assert!((whole.volume() - 2.0).abs() < 1e-14);
        let e = parse_nemoh("coer", &text.replace("2 3 7 6", "2 3 7 60"), Some(true))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("coer:15:") && e.contains("vertex 60"), "{e}");
    }
}
