//! METIS on the graph of a symmetric pattern's supervariables: runs of consecutive equations
//! with the same column pattern (the dofs of one node) become one vertex weighted by its size.
//! Nested dissection for the fill-reducing ordering ([`metis_order`]), and the top vertex
//! separator for the two subdomains factored at once ([`metis_separator`]).
use super::LinearError;
use metis_sys::idx_t;
use std::sync::Mutex;

/// METIS is called by one thread at a time: its random number generator is process-wide state,
/// and calls from two threads at once (two solvers analysing at the same time) gave orderings
/// that differ from run to run.
static METIS: Mutex<()> = Mutex::new(());

/// The supervariable graph in METIS's CSR arrays, and the equations of each vertex.
struct NodeGraph {
    /// (first equation, count) of each vertex.
    members: Vec<(usize, usize)>,
    xadj: Vec<idx_t>,
    adjncy: Vec<idx_t>,
    vwgt: Vec<idx_t>,
}

fn too_large() -> LinearError {
    LinearError::Faer("graph too large for METIS's 32-bit indices".into())
}

fn idx(v: usize) -> Result<idx_t, LinearError> {
    idx_t::try_from(v).map_err(|_| too_large())
}

impl NodeGraph {
    fn new(pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>) -> Result<Self, LinearError> {
        let n = pattern.ncols();
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let col = |j: usize| &ri[cp[j]..cp[j + 1]];
        let mut group = vec![0usize; n];
        let mut members: Vec<(usize, usize)> = Vec::new();
        for j in 0..n {
            if j > 0 && col(j) == col(j - 1) {
                members.last_mut().expect("j > 0").1 += 1;
            } else {
                members.push((j, 1));
            }
            group[j] = members.len() - 1;
        }
        let mut xadj = Vec::with_capacity(members.len() + 1);
        let mut adjncy = Vec::new();
        let mut vwgt = Vec::with_capacity(members.len());
        xadj.push(0);
        for (g, &(j, count)) in members.iter().enumerate() {
            let mut last = usize::MAX;
            for &i in col(j) {
                let h = group[i];
                if h != g && h != last {
                    adjncy.push(idx(h)?);
                    last = h;
                }
            }
            xadj.push(idx(adjncy.len())?);
            vwgt.push(idx(count)?);
        }
        Ok(Self {
            members,
            xadj,
            adjncy,
            vwgt,
        })
    }

    fn options() -> [idx_t; metis_sys::METIS_NOPTIONS as usize] {
        let mut options = [0 as idx_t; metis_sys::METIS_NOPTIONS as usize];
        // SAFETY: the array has the NOPTIONS entries METIS_SetDefaultOptions writes
        unsafe { metis_sys::METIS_SetDefaultOptions(options.as_mut_ptr()) };
        options
    }
}

/// METIS's nested dissection (`METIS_NodeND`) of a symmetric pattern, on the graph of its
/// supervariables. Returns `order[new] = old`.
pub(super) fn metis_order(
    pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
) -> Result<Vec<usize>, LinearError> {
    let n = pattern.ncols();
    let mut g = NodeGraph::new(pattern)?;
    let mut nv = idx(g.members.len())?;
    let mut perm = vec![0 as idx_t; g.members.len()];
    let mut iperm = vec![0 as idx_t; g.members.len()];
    let mut options = NodeGraph::options();
    let _one_at_a_time = METIS.lock().unwrap_or_else(|e| e.into_inner());
    // SAFETY: the arrays have the lengths METIS_NodeND reads and writes (nv + 1, xadj[nv], nv,
    // NOPTIONS, nv, nv), and METIS keeps no pointer past the call
    let status = unsafe {
        metis_sys::METIS_NodeND(
            &mut nv,
            g.xadj.as_mut_ptr(),
            g.adjncy.as_mut_ptr(),
            g.vwgt.as_mut_ptr(),
            options.as_mut_ptr(),
            perm.as_mut_ptr(),
            iperm.as_mut_ptr(),
        )
    };
    if status != metis_sys::rstatus_et_METIS_OK {
        return Err(LinearError::Faer(format!("METIS_NodeND failed ({status})")));
    }
    let mut out = Vec::with_capacity(n);
    for &v in &perm {
        let (first, count) = g.members[v as usize];
        out.extend(first..first + count);
    }
    Ok(out)
}

/// METIS's vertex separator (`METIS_ComputeVertexSeparator`, the top level of its nested
/// dissection) of a symmetric pattern, on the graph of its supervariables: per equation 0 or 1
/// (the two parts) or 2 (the separator).
pub(super) fn metis_separator(
    pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
) -> Result<Vec<u8>, LinearError> {
    let n = pattern.ncols();
    let mut g = NodeGraph::new(pattern)?;
    let mut nv = idx(g.members.len())?;
    let mut sepsize: idx_t = 0;
    let mut part = vec![0 as idx_t; g.members.len()];
    let mut options = NodeGraph::options();
    let _one_at_a_time = METIS.lock().unwrap_or_else(|e| e.into_inner());
    // SAFETY: the arrays have the lengths METIS_ComputeVertexSeparator reads and writes (nv + 1,
    // xadj[nv], nv, NOPTIONS, nv), and METIS keeps no pointer past the call
    let status = unsafe {
        metis_sys::METIS_ComputeVertexSeparator(
            &mut nv,
            g.xadj.as_mut_ptr(),
            g.adjncy.as_mut_ptr(),
            g.vwgt.as_mut_ptr(),
            options.as_mut_ptr(),
            &mut sepsize,
            part.as_mut_ptr(),
        )
    };
    if status != metis_sys::rstatus_et_METIS_OK {
        return Err(LinearError::Faer(format!(
            "METIS_ComputeVertexSeparator failed ({status})"
        )));
    }
    let mut out = vec![0u8; n];
    for (v, &(first, count)) in g.members.iter().enumerate() {
        out[first..first + count].fill(part[v].clamp(0, 2) as u8);
    }
    Ok(out)
}
