//! [`Buf`]: a buffer of fixed capacity, sized at build time, that never grows.

use alloc::vec::Vec;

/// A buffer of fixed capacity that remembers whether a push found it full (the item is
/// then dropped, and the integration that needed it reports NaN rather than a value computed
/// from incomplete data). Derefs to the `Vec` for reading.
#[derive(Debug)]
pub(crate) struct Buf<T> {
    v: Vec<T>,
    pub(crate) lost: bool,
}

impl<T> Buf<T> {
    pub(crate) fn with_capacity(n: usize) -> Buf<T> {
        Buf {
            v: Vec::with_capacity(n),
            lost: false,
        }
    }
}

/// Written by hand: a derived clone (a `Vec` clone) would keep the contents but drop the
/// spare capacity, and the capacity is the buffer's size limit.
impl<T: Clone> Clone for Buf<T> {
    fn clone(&self) -> Buf<T> {
        let mut v = Vec::with_capacity(self.v.capacity());
        v.extend_from_slice(&self.v);
        Buf { v, lost: self.lost }
    }
}

impl<T> core::ops::Deref for Buf<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.v
    }
}

impl<T> core::ops::DerefMut for Buf<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.v
    }
}

/// Appends `x` if there is room; otherwise drops it and marks the buffer as lost.
#[inline]
pub(crate) fn push<T>(v: &mut Buf<T>, x: T) {
    if v.v.len() < v.v.capacity() {
        v.v.push(x);
    } else {
        v.lost = true;
    }
}
