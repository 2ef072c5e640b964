//! Abaqus / CalculiX input (`.inp`): mesh data only, to be included in a deck
//! (`*INCLUDE, INPUT=mesh.inp`).
//!
//! Written: `*NODE` (ids from 1; x, y in 2D, x, y, z in 3D),
//! `*ELEMENT, TYPE=CPE4, ELSET=BLOCK` (plane strain, 4-node bilinear) or
//! `TYPE=C3D8`, `*ELSET, ELSET=ALL` (= BLOCK), `*NSET` for every node set
//! (upper-case names: TOP, BOTTOM, LEADING, TRAILING, FREE; 3D also FRONT,
//! BACK), and element-face surfaces `*SURFACE, NAME=S_BOTTOM, TYPE=ELEMENT`
//! (also S_TRAILING, S_TOP, S_LEADING; 3D S_FRONT, S_BACK) with Abaqus face
//! labels (CPE4: S1 = nodes 1-2, S2 = 2-3, S3 = 3-4, S4 = 4-1; C3D8: S1..S6).
//! A structured mesh also gets the comment line `** grid: nx = 32, ny = 8`
//! (3D: `** grid: nx = 32, ny = 8, nz = 20`), which the reader turns back
//! into [`QuadMesh::grid`] / [`HexMesh::grid`] and [`HexMesh::layers`].
//!
//! Read: [`read_inp`] / [`read_inp_hex`] accept what is written here and the
//! common variants (keywords in any case, `GENERATE` sets, sets named inside
//! sets, `**` comments, element data continued on the next line); keywords
//! they do not use are skipped. Every error names the file and line.

use super::View;
use crate::mesh::{Grid, HexMesh, MeshError, NodeSets, QuadMesh};
use std::collections::{BTreeMap, HashMap};
use std::fmt::Write;
use std::path::Path;

/// `.inp` text of a quad mesh (CPE4).
pub fn write_inp(mesh: &QuadMesh) -> String {
    render(&View::quad(mesh))
}

/// `.inp` text of a hex mesh (C3D8).
pub fn write_inp_hex(mesh: &HexMesh) -> String {
    render(&View::hex(mesh))
}

fn id_lines(s: &mut String, ids: impl Iterator<Item = usize>) {
    let ids: Vec<String> = ids.map(|i| i.to_string()).collect();
    for chunk in ids.chunks(16) {
        let _ = writeln!(s, "{}", chunk.join(", "));
    }
}

fn render(v: &View) -> String {
    let mut s = String::new();
    let (etype, what) = if v.dim == 2 {
        ("CPE4", "plane strain 4-node quadrilaterals")
    } else {
        ("C3D8", "8-node hexahedra")
    };
    let _ = writeln!(
        s,
        "** treadwear block mesh: {} nodes, {} {what}; units mm",
        v.points.len(),
        v.cells.len()
    );
    let _ = writeln!(
        s,
        "** node sets: TOP (glued), BOTTOM (contact), LEADING (min x), TRAILING (max x), FREE (boundary without TOP)"
    );
    if let Some(Grid { nx, ny }) = v.grid {
        let nz = v
            .layers
            .map(|nz| format!(", nz = {nz}"))
            .unwrap_or_default();
        let _ = writeln!(s, "{GRID_COMMENT} nx = {nx}, ny = {ny}{nz}");
    }
    s.push_str("*NODE\n");
    for (i, p) in v.points.iter().enumerate() {
        if v.dim == 2 {
            let _ = writeln!(s, "{}, {}, {}", i + 1, super::num(p[0]), super::num(p[1]));
        } else {
            let _ = writeln!(
                s,
                "{}, {}, {}, {}",
                i + 1,
                super::num(p[0]),
                super::num(p[1]),
                super::num(p[2])
            );
        }
    }
    let _ = writeln!(s, "*ELEMENT, TYPE={etype}, ELSET=BLOCK");
    for (k, c) in v.cells.iter().enumerate() {
        let ids: Vec<String> = c.iter().map(|i| (i + 1).to_string()).collect();
        let _ = writeln!(s, "{}, {}", k + 1, ids.join(", "));
    }
    s.push_str("*ELSET, ELSET=ALL\nBLOCK\n");
    for (name, set) in v.node_sets.iter() {
        let _ = writeln!(s, "*NSET, NSET={}", name.to_uppercase());
        id_lines(&mut s, set.iter().map(|i| i + 1));
    }
    for (name, faces) in &v.face_sets {
        if faces.is_empty() {
            continue;
        }
        let _ = writeln!(s, "*SURFACE, NAME=S_{}, TYPE=ELEMENT", name.to_uppercase());
        for (e, f, _) in faces {
            let _ = writeln!(s, "{}, S{}", e + 1, f + 1);
        }
    }
    s
}

/// Start of the comment line that carries the structured grid size.
const GRID_COMMENT: &str = "** grid:";

/// The grid size of a `** grid: nx = .., ny = ..[, nz = ..]` line:
/// `(nx, ny, nz)`.
fn grid_comment(
    line: &str,
    file: &Path,
    line_no: usize,
) -> Result<(Grid, Option<usize>), MeshError> {
    let rest = &line[GRID_COMMENT.len()..];
    let mut v: HashMap<String, usize> = HashMap::new();
    for part in rest.split(',') {
        let mut kv = part.splitn(2, '=');
        let (k, val) = (
            kv.next().unwrap_or("").trim(),
            kv.next().unwrap_or("").trim(),
        );
        let n = val
            .parse::<usize>()
            .ok()
            .filter(|n| *n >= 1)
            .ok_or_else(|| {
                err(
                    file,
                    line_no,
                    format!(
                        "grid size '{}' is not 'name = count' with a count >= 1",
                        part.trim()
                    ),
                )
            })?;
        v.insert(k.to_lowercase(), n);
    }
    match (v.get("nx"), v.get("ny")) {
        (Some(&nx), Some(&ny)) => Ok((Grid { nx, ny }, v.get("nz").copied())),
        _ => Err(err(file, line_no, "grid line needs nx = .. and ny = ..")),
    }
}

/// Parsed `.inp` content, dimension-independent.
struct Parsed {
    /// Node coordinates in file order, with their ids.
    nodes: Vec<(usize, Vec<f64>, usize)>,
    /// Elements: (type, id, node ids, line).
    elements: Vec<(String, usize, Vec<usize>, usize)>,
    nsets: BTreeMap<String, Vec<usize>>,
    /// The grid comment line, if any: (grid, layers, line).
    grid: Option<(Grid, Option<usize>, usize)>,
}

fn err(file: &Path, line: usize, reason: impl Into<String>) -> MeshError {
    MeshError::Parse {
        file: file.to_path_buf(),
        line,
        reason: reason.into(),
    }
}

fn nodes_per_element(t: &str) -> Option<usize> {
    match t {
        "CPE4" | "CPE4R" | "CPE4H" | "CPS4" | "CPS4R" | "CAX4" => Some(4),
        "C3D8" | "C3D8R" | "C3D8H" | "C3D8I" => Some(8),
        _ => None,
    }
}

/// Keyword line -> (KEYWORD, params map with upper-case keys).
fn keyword(line: &str) -> (String, HashMap<String, String>) {
    let mut parts = line[1..].split(',');
    let kw = parts.next().unwrap_or("").trim().to_uppercase();
    let mut params = HashMap::new();
    for p in parts {
        let mut kv = p.splitn(2, '=');
        let k = kv.next().unwrap_or("").trim().to_uppercase();
        let v = kv.next().unwrap_or("").trim().to_string();
        if !k.is_empty() {
            params.insert(k, v);
        }
    }
    (kw, params)
}

/// The data block the reader is in.
#[derive(PartialEq)]
enum Block {
    None,
    Node,
    /// (element type, nodes per element, ELSET=)
    Element(String, usize, Option<String>),
    /// (set name, GENERATE)
    Nset(String, bool),
    Elset(String, bool),
}

/// Reader state: what is parsed so far, the current block and an element
/// continued on the next line.
struct Reader<'a> {
    file: &'a Path,
    p: Parsed,
    block: Block,
    elsets: BTreeMap<String, Vec<usize>>,
    node_ids: HashMap<usize, usize>,
    element_ids: HashMap<usize, usize>,
    pending: Vec<usize>,
    pending_line: usize,
}

impl Reader<'_> {
    fn int(&self, tok: &str, line: usize, what: &str) -> Result<usize, MeshError> {
        tok.trim().parse::<usize>().map_err(|_| {
            err(
                self.file,
                line,
                format!("'{}' is not a valid {what}", tok.trim()),
            )
        })
    }

    fn incomplete(&self) -> Result<(), MeshError> {
        if self.pending.is_empty() {
            Ok(())
        } else {
            Err(err(
                self.file,
                self.pending_line,
                "element data line is incomplete (too few node ids)",
            ))
        }
    }

    /// A `*KEYWORD, ...` line: start its block.
    fn keyword_line(&mut self, line: &str, line_no: usize) -> Result<(), MeshError> {
        self.incomplete()?;
        let file = self.file;
        let (kw, params) = keyword(line);
        let named = |key: &str, what: &str| {
            params
                .get(key)
                .filter(|n| !n.is_empty())
                .map(|n| n.to_uppercase())
                .ok_or_else(|| err(file, line_no, format!("*{key} without a name ({what})")))
        };
        self.block = match kw.as_str() {
            "NODE" => Block::Node,
            "ELEMENT" => {
                let t = params
                    .get("TYPE")
                    .map(|t| t.to_uppercase())
                    .ok_or_else(|| {
                        err(
                            file,
                            line_no,
                            "*ELEMENT without TYPE= (expected TYPE=CPE4 or TYPE=C3D8)",
                        )
                    })?;
                let n = nodes_per_element(&t).ok_or_else(|| {
                    err(
                        file,
                        line_no,
                        format!("element type {t} is not supported (4-node quads CPE4/CPS4 or 8-node hexahedra C3D8)"),
                    )
                })?;
                Block::Element(t, n, params.get("ELSET").map(|s| s.to_uppercase()))
            }
            "NSET" => Block::Nset(named("NSET", "NSET=...")?, params.contains_key("GENERATE")),
            "ELSET" => Block::Elset(
                named("ELSET", "ELSET=...")?,
                params.contains_key("GENERATE"),
            ),
            _ => Block::None,
        };
        if let (Block::Node, Some(n)) = (&self.block, params.get("NSET")) {
            self.p.nsets.entry(n.to_uppercase()).or_default();
        }
        Ok(())
    }

    /// A `*NODE` data line: id, 2 or 3 coordinates.
    fn node_line(&mut self, toks: &[&str], line_no: usize) -> Result<(), MeshError> {
        let id = self.int(toks[0], line_no, "node id")?;
        let coords: Vec<f64> = toks[1..]
            .iter()
            .filter(|t| !t.is_empty())
            .map(|t| {
                t.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            self.file,
                            line_no,
                            format!("node {id}: coordinate '{t}' is not a finite number"),
                        )
                    })
            })
            .collect::<Result<_, _>>()?;
        if coords.is_empty() || coords.len() > 3 {
            return Err(err(
                self.file,
                line_no,
                format!(
                    "node {id}: expected 2 or 3 coordinates, found {}",
                    coords.len()
                ),
            ));
        }
        if self.node_ids.insert(id, self.p.nodes.len()).is_some() {
            return Err(err(
                self.file,
                line_no,
                format!("node {id} is defined twice"),
            ));
        }
        self.p.nodes.push((id, coords, line_no));
        Ok(())
    }

    /// An `*ELEMENT` data line (an element may continue on the next line).
    fn element_line(
        &mut self,
        toks: &[&str],
        line_no: usize,
        t: &str,
        n: usize,
        elset: Option<&str>,
    ) -> Result<(), MeshError> {
        let file = self.file;
        if self.pending.is_empty() {
            self.pending_line = line_no;
        }
        for tok in toks.iter().filter(|t| !t.is_empty()) {
            let v = self.int(tok, line_no, "element or node id")?;
            self.pending.push(v);
        }
        let pl = self.pending_line;
        if self.pending.len() > n + 1 {
            return Err(err(
                file,
                pl,
                format!(
                    "element {} of type {t} has {} node ids, expected {n}",
                    self.pending[0],
                    self.pending.len() - 1
                ),
            ));
        }
        if self.pending.len() < n + 1 {
            return Ok(());
        }
        let id = self.pending[0];
        if let Some(nid) = self.pending[1..]
            .iter()
            .find(|nid| !self.node_ids.contains_key(nid))
        {
            return Err(err(
                file,
                pl,
                format!("element {id} uses node {nid}, which is not defined (above)"),
            ));
        }
        if self.element_ids.insert(id, self.p.elements.len()).is_some() {
            return Err(err(file, pl, format!("element {id} is defined twice")));
        }
        if let Some(es) = elset {
            self.elsets.entry(es.to_string()).or_default().push(id);
        }
        let nodes = self.pending[1..].to_vec();
        self.p.elements.push((t.to_string(), id, nodes, pl));
        self.pending.clear();
        Ok(())
    }

    /// A `*NSET` / `*ELSET` data line: ids, names of sets above, or
    /// `first, last[, increment]` with GENERATE.
    fn set_line(
        &mut self,
        toks: &[&str],
        line_no: usize,
        name: &str,
        generate: bool,
        is_node: bool,
    ) -> Result<(), MeshError> {
        let file = self.file;
        let mut ids = Vec::new();
        if generate {
            let v: Vec<usize> = toks
                .iter()
                .filter(|t| !t.is_empty())
                .map(|t| self.int(t, line_no, "GENERATE value"))
                .collect::<Result<_, _>>()?;
            let (a, b, step) = match v.as_slice() {
                [a, b] => (*a, *b, 1),
                [a, b, c] => (*a, *b, *c),
                _ => {
                    return Err(err(
                        file,
                        line_no,
                        "GENERATE line must be: first, last[, increment]",
                    ))
                }
            };
            if step == 0 || b < a {
                return Err(err(
                    file,
                    line_no,
                    format!("GENERATE {a}, {b}, {step}: need first <= last and increment > 0"),
                ));
            }
            // Every id of the range must be defined above, so a range longer
            // than the ids defined is refused at its first undefined id,
            // without listing the range (`1, 18446744073709551615`).
            let (known, what) = if is_node {
                (&self.node_ids, "node")
            } else {
                (&self.element_ids, "element")
            };
            if (b - a) / step >= known.len() {
                if let Some(i) = (a..=b)
                    .step_by(step)
                    .take(known.len() + 1)
                    .find(|i| !known.contains_key(i))
                {
                    return Err(err(
                        file,
                        line_no,
                        format!("set {name} lists {what} {i}, which is not defined (above)"),
                    ));
                }
            }
            ids.extend((a..=b).step_by(step));
        } else {
            for tok in toks.iter().filter(|t| !t.is_empty()) {
                if let Ok(i) = tok.parse::<usize>() {
                    ids.push(i);
                    continue;
                }
                let key = tok.to_uppercase();
                let named = if is_node {
                    self.p.nsets.get(&key)
                } else {
                    self.elsets.get(&key)
                };
                match named {
                    Some(v) => ids.extend(v.iter().copied()),
                    None => {
                        return Err(err(
                            file,
                            line_no,
                            format!("'{tok}' is neither an id nor a set defined above"),
                        ))
                    }
                }
            }
        }
        let (known, what) = if is_node {
            (&self.node_ids, "node")
        } else {
            (&self.element_ids, "element")
        };
        if let Some(i) = ids.iter().find(|i| !known.contains_key(i)) {
            return Err(err(
                file,
                line_no,
                format!("set {name} lists {what} {i}, which is not defined (above)"),
            ));
        }
        let target = if is_node {
            self.p.nsets.entry(name.to_string()).or_default()
        } else {
            self.elsets.entry(name.to_string()).or_default()
        };
        target.extend(ids);
        Ok(())
    }

    /// One data line of the current block.
    fn data_line(&mut self, line: &str, line_no: usize) -> Result<(), MeshError> {
        let toks: Vec<&str> = line.split(',').map(|t| t.trim()).collect();
        match std::mem::replace(&mut self.block, Block::None) {
            Block::None => Ok(()),
            Block::Node => {
                self.block = Block::Node;
                self.node_line(&toks, line_no)
            }
            Block::Element(t, n, elset) => {
                let r = self.element_line(&toks, line_no, &t, n, elset.as_deref());
                self.block = Block::Element(t, n, elset);
                r
            }
            Block::Nset(name, generate) => {
                let r = self.set_line(&toks, line_no, &name, generate, true);
                self.block = Block::Nset(name, generate);
                r
            }
            Block::Elset(name, generate) => {
                let r = self.set_line(&toks, line_no, &name, generate, false);
                self.block = Block::Elset(name, generate);
                r
            }
        }
    }
}

fn parse(text: &str, file: &Path) -> Result<Parsed, MeshError> {
    let mut r = Reader {
        file,
        p: Parsed {
            nodes: Vec::new(),
            elements: Vec::new(),
            nsets: BTreeMap::new(),
            grid: None,
        },
        block: Block::None,
        elsets: BTreeMap::new(),
        node_ids: HashMap::new(),
        element_ids: HashMap::new(),
        pending: Vec::new(),
        pending_line: 0,
    };
    for (k, raw) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = raw.trim();
        if line.starts_with(GRID_COMMENT) {
            let (g, nz) = grid_comment(line, file, line_no)?;
            r.p.grid = Some((g, nz, line_no));
        } else if line.is_empty() || line.starts_with("**") {
            continue;
        } else if line.starts_with('*') {
            r.keyword_line(line, line_no)?;
        } else {
            r.data_line(line, line_no)?;
        }
    }
    r.incomplete()?;
    let Reader {
        mut p, node_ids, ..
    } = r;
    if p.nodes.is_empty() {
        return Err(err(file, 1, "no *NODE data found"));
    }
    if p.elements.is_empty() {
        return Err(err(file, 1, "no *ELEMENT data found"));
    }
    // Node sets as 0-based indices.
    for v in p.nsets.values_mut() {
        let mut idx: Vec<usize> = v.iter().map(|i| node_ids[i]).collect();
        idx.sort_unstable();
        idx.dedup();
        *v = idx;
    }
    for el in p.elements.iter_mut() {
        for n in el.2.iter_mut() {
            *n = node_ids[n];
        }
    }
    Ok(p)
}

fn lower_sets(sets: BTreeMap<String, Vec<usize>>) -> NodeSets {
    let mut out = NodeSets::default();
    for (k, v) in sets {
        out.insert(k.to_lowercase(), v);
    }
    out
}

/// The grid line (if any) must agree with the node and element counts; a
/// 3D mesh (`solid`) needs its layers `nz` on the line.
fn check_grid(
    grid: Option<(Grid, Option<usize>, usize)>,
    solid: bool,
    nodes: usize,
    elements: usize,
    file: &Path,
) -> Result<(), MeshError> {
    let Some((Grid { nx, ny }, nz, line)) = grid else {
        return Ok(());
    };
    // Node and element counts of the grid; `None` if they overflow (a
    // damaged line: no file has that many).
    let count = |dims: &[usize]| dims.iter().try_fold(1usize, |p, &d| p.checked_mul(d));
    let (n, e, says) = match (solid, nz) {
        (false, None) => (
            count(&[nx.saturating_add(1), ny.saturating_add(1)]),
            count(&[nx, ny]),
            format!("nx = {nx}, ny = {ny}"),
        ),
        (true, Some(nz)) => (
            count(&[
                nx.saturating_add(1),
                ny.saturating_add(1),
                nz.saturating_add(1),
            ]),
            count(&[nx, ny, nz]),
            format!("nx = {nx}, ny = {ny}, nz = {nz}"),
        ),
        (false, Some(_)) => return Err(err(file, line, "nz on the grid line of a plane mesh")),
        (true, None) => return Err(err(file, line, "the grid line of a 3D mesh needs nz = ..")),
    };
    match (n, e) {
        (Some(n), Some(e)) if (n, e) == (nodes, elements) => Ok(()),
        (Some(n), Some(e)) => Err(err(
            file,
            line,
            format!("the grid line says {says}: {n} nodes and {e} elements, the file has {nodes} and {elements}"),
        )),
        _ => Err(err(
            file,
            line,
            format!("the grid line says {says}: more nodes than can be counted, the file has {nodes} nodes and {elements} elements"),
        )),
    }
}

/// Read a plane 4-node mesh written by [`write_inp`] (or any `.inp` with
/// CPE4/CPS4 elements). Node set names become lower case (`TOP` -> `top`);
/// node ids become 0-based in file order. `file` names the source in errors.
pub fn read_inp(text: &str, file: &Path) -> crate::Result<QuadMesh> {
    let p = parse(text, file)?;
    let mut nodes = Vec::with_capacity(p.nodes.len());
    for (id, c, line) in &p.nodes {
        if c.len() < 2 {
            return Err(err(
                file,
                *line,
                format!("node {id}: a plane mesh needs x and y"),
            )
            .into());
        }
        if c.len() == 3 && c[2] != 0.0 {
            return Err(err(
                file,
                *line,
                format!(
                    "node {id} has z = {} (not a plane mesh; use read_inp_hex for C3D8)",
                    c[2]
                ),
            )
            .into());
        }
        nodes.push([c[0], c[1]]);
    }
    let mut elements = Vec::with_capacity(p.elements.len());
    for (t, id, n, line) in &p.elements {
        if n.len() != 4 {
            return Err(err(file, *line, format!("element {id} is {t}: read_inp reads 4-node plane elements (use read_inp_hex for C3D8)")).into());
        }
        let el = [n[0], n[1], n[2], n[3]];
        let area = crate::polygon::signed_area(&el.map(|k| nodes[k]));
        if area.is_nan() || area <= 0.0 {
            let ids: Vec<String> = el.iter().map(|&k| p.nodes[k].0.to_string()).collect();
            return Err(err(
                file,
                *line,
                format!(
                    "element {id} (nodes {}) is inverted or degenerate: its nodes run clockwise or enclose no area ({area:.3e} mm^2); a plane element's nodes go counter-clockwise",
                    ids.join(" ")
                ),
            )
            .into());
        }
        elements.push(el);
    }
    check_grid(p.grid, false, nodes.len(), elements.len(), file)?;
    let grid = p.grid.map(|(g, _, _)| g);
    Ok(QuadMesh {
        nodes,
        elements,
        node_sets: lower_sets(p.nsets),
        grid,
    })
}

/// Read an 8-node hexahedral mesh written by [`write_inp_hex`] (or any `.inp`
/// with C3D8 elements); see [`read_inp`].
pub fn read_inp_hex(text: &str, file: &Path) -> crate::Result<HexMesh> {
    let p = parse(text, file)?;
    let mut nodes = Vec::with_capacity(p.nodes.len());
    for (id, c, line) in &p.nodes {
        if c.len() != 3 {
            return Err(err(
                file,
                *line,
                format!("node {id}: a 3D mesh needs x, y and z"),
            )
            .into());
        }
        nodes.push([c[0], c[1], c[2]]);
    }
    let mut elements = Vec::with_capacity(p.elements.len());
    for (t, id, n, line) in &p.elements {
        if n.len() != 8 {
            return Err(err(file, *line, format!("element {id} is {t}: read_inp_hex reads 8-node hexahedra (use read_inp for CPE4)")).into());
        }
        elements.push([n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7]]);
    }
    check_grid(p.grid, true, nodes.len(), elements.len(), file)?;
    let grid = p.grid.map(|(g, _, _)| g);
    let layers = p.grid.and_then(|(_, nz, _)| nz);
    Ok(HexMesh {
        nodes,
        elements,
        node_sets: lower_sets(p.nsets),
        grid,
        layers,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::extrude;

    #[test]
    fn round_trip_2d_and_3d() {
        let m = QuadMesh::rectangle(30.0, 11.245, 25, 9);
        let text = write_inp(&m);
        let back = read_inp(&text, Path::new("m.inp")).unwrap();
        assert_eq!(back, m);
        let h = extrude(&m, 20.0, 20).unwrap();
        let back = read_inp_hex(&write_inp_hex(&h), Path::new("h.inp")).unwrap();
        assert_eq!(back, h);
        // A 3D file given to the 2D reader names the problem.
        let e = read_inp(&write_inp_hex(&h), Path::new("h.inp"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("h.inp:") && e.contains("read_inp_hex"), "{e}");
    }

    #[test]
    fn errors_name_the_line() {
        let bad = "*NODE\n1, 0, 0\n2, 1, 0\n3, 1, x\n";
        let e = read_inp(bad, Path::new("b.inp")).unwrap_err().to_string();
        assert!(e.starts_with("b.inp:4:"), "{e}");
        let bad = "*NODE\n1, 0, 0\n2, 1, 0\n3, 1, 1\n*ELEMENT, TYPE=CPE4\n1, 1, 2, 3, 9\n";
        let e = read_inp(bad, Path::new("b.inp")).unwrap_err().to_string();
        assert!(e.starts_with("b.inp:6:") && e.contains("node 9"), "{e}");
        let bad = "*NODE\n1, 0, 0\n*ELEMENT, TYPE=S4R\n";
        let e = read_inp(bad, Path::new("b.inp")).unwrap_err().to_string();
        assert!(e.starts_with("b.inp:3:") && e.contains("S4R"), "{e}");
        let ok = "*node\n1,0,0\n2,1,0\n3,1,1\n4,0,1\n*element, type=CPE4, elset=E\n1, 1, 2,\n 3, 4\n*nset, nset=Top, generate\n3, 4\n*nset,nset=both\nTOP, 1\n";
        let m = read_inp(ok, Path::new("ok.inp")).unwrap();
        assert_eq!(m.elements, vec![[0, 1, 2, 3]]);
        assert_eq!(m.node_set("top").unwrap(), &[2, 3]);
        assert_eq!(m.node_set("both").unwrap(), &[0, 2, 3]);
    }
}
