//! METIS's nested dissection ordering of a symmetric pattern, on the graph of its supervariables.
use super::LinearError;

/// METIS's nested dissection (`METIS_NodeND`) of a symmetric pattern, on the graph of its
/// supervariables: runs of consecutive equations with the same column pattern (the dofs of one
/// node) become one vertex weighted by its size. Returns `order[new] = old`.
pub(super) fn metis_order(
    pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
) -> Result<Vec<usize>, LinearError> {
    let n = pattern.ncols();
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    let col = |j: usize| &ri[cp[j]..cp[j + 1]];
    let mut group = vec![0usize; n];
    let mut members: Vec<(usize, usize)> = Vec::new(); // (first equation, count)
    for j in 0..n {
        if j > 0 && col(j) == col(j - 1) {
            members.last_mut().expect("j > 0").1 += 1;
        } else {
            members.push((j, 1));
        }
        group[j] = members.len() - 1;
    }
    let too_large = || LinearError::Faer("graph too large for METIS's 32-bit indices".into());
    let idx = |v: usize| metis_sys::idx_t::try_from(v).map_err(|_| too_large());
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
    let mut nv = idx(members.len())?;
    let mut perm = vec![0 as metis_sys::idx_t; members.len()];
    let mut iperm = vec![0 as metis_sys::idx_t; members.len()];
    let mut options = [0 as metis_sys::idx_t; metis_sys::METIS_NOPTIONS as usize];
    // SAFETY: the arrays have the lengths METIS_NodeND reads and writes (nv + 1, xadj[nv], nv,
    // NOPTIONS, nv, nv), and METIS keeps no pointer past the call
    let status = unsafe {
        metis_sys::METIS_SetDefaultOptions(options.as_mut_ptr());
        metis_sys::METIS_NodeND(
            &mut nv,
            xadj.as_mut_ptr(),
            adjncy.as_mut_ptr(),
            vwgt.as_mut_ptr(),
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
        let (first, count) = members[v as usize];
        out.extend(first..first + count);
    }
    Ok(out)
}
