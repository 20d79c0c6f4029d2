//! Buffers a [`super::LinearSolver`] keeps from one factorisation to the next: the L D Lᵀ
//! values of the last factor (given back when its [`super::Factored`] is dropped) and faer's
//! workspace. Fresh buffers of this size (at 1 M dofs 835 MB of values and 340 MB of workspace
//! per factorisation) come from the OS as untouched pages and go back to it when freed; the
//! page faults and the TLB shootdowns of the unmapping cost as much as a third of the numeric
//! factorisation on a two-core virtual machine. A kept buffer is only cleared.
use super::LinearError;
use crate::scalar::Float;
use faer::dyn_stack::{MemStack, StackReq};
use std::any::Any;
use std::mem::MaybeUninit;
use std::sync::Mutex;

/// The kept buffers (empty until the first factorisation).
#[derive(Default)]
pub(super) struct Spare {
    /// faer's workspace, as bytes.
    scratch: Mutex<Vec<MaybeUninit<u8>>>,
    /// The values of the last factor dropped (a `Vec<F>` of the precision it was made in).
    values: Mutex<Option<Box<dyn Any + Send>>>,
}

impl Spare {
    /// `len` zeros: the kept vector of values if it is of precision F, else a new one.
    pub(super) fn values<F: Float>(&self, len: usize) -> Result<Vec<F>, LinearError> {
        let kept = self
            .values
            .lock()
            .ok()
            .and_then(|mut v| v.take())
            .and_then(|b| b.downcast::<Vec<F>>().ok());
        let mut values = kept.map(|b| *b).unwrap_or_default();
        values.clear();
        values
            .try_reserve_exact(len)
            .map_err(|_| LinearError::Faer(format!("no memory for {len} factor entries")))?;
        values.resize(len, F::zero());
        Ok(values)
    }

    /// Keep `values` for the next factorisation.
    pub(super) fn keep_values<F: Float>(&self, values: Vec<F>) {
        if let Ok(mut v) = self.values.lock() {
            *v = Some(Box::new(values));
        }
    }

    /// Run `f` on a workspace of at least `req`, the kept one grown if it is smaller.
    pub(super) fn with_scratch<R>(
        &self,
        req: StackReq,
        f: impl FnOnce(&mut MemStack) -> R,
    ) -> Result<R, LinearError> {
        let bytes = req.unaligned_bytes_required();
        let mut kept = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        if kept.len() < bytes {
            kept.clear();
            kept.try_reserve_exact(bytes).map_err(|_| {
                LinearError::Faer("no memory for the factorisation workspace".into())
            })?;
            kept.resize(bytes, MaybeUninit::uninit());
        }
        Ok(f(MemStack::new(&mut kept)))
    }
}
