//! Buffers kept from one draw to the next.
//!
//! A draw allocates its vertex-stage output and, per chunk, its set-up triangles: for a
//! 70k-triangle mesh about 15 MB, freed when the draw ends. Allocated afresh each frame,
//! the allocator hands that memory back to the system and every frame faults it in again,
//! page by page (a tenth of a frame's time in the kernel). The framebuffer keeps these
//! buffers instead ([`Buffers`], up to [`KEPT_BYTES`]), emptied, for the next draw into it.

use std::any::{Any, TypeId};
use std::collections::HashMap;

/// The most a [`Buffers`] keeps, in bytes of capacity; a buffer that would pass it is freed.
pub const KEPT_BYTES: usize = 64 << 20;

/// Empty vectors of any element type, kept for reuse (see the module docs).
#[derive(Default)]
pub struct Buffers {
    kept: HashMap<TypeId, Vec<Box<dyn Any + Send + Sync>>>,
    bytes: usize,
}

impl Buffers {
    /// An empty vector of `T`: one kept earlier (with its capacity), else a new one.
    pub fn take<T: Send + Sync + 'static>(&mut self) -> Vec<T> {
        let Some(v) = self.kept.get_mut(&TypeId::of::<Vec<T>>()).and_then(Vec::pop) else {
            return Vec::new();
        };
        let v = *v.downcast::<Vec<T>>().expect("kept under its own type");
        self.bytes -= bytes_of(&v);
        v
    }

    /// Keeps `v`, emptied, for a later [`Buffers::take`], unless that would keep more than
    /// [`KEPT_BYTES`].
    pub fn keep<T: Send + Sync + 'static>(&mut self, mut v: Vec<T>) {
        v.clear();
        let bytes = bytes_of(&v);
        if bytes == 0 || self.bytes + bytes > KEPT_BYTES {
            return;
        }
        self.bytes += bytes;
        self.kept.entry(TypeId::of::<Vec<T>>()).or_default().push(Box::new(v));
    }

    /// Bytes of capacity kept.
    pub fn bytes(&self) -> usize {
        self.bytes
    }
}

fn bytes_of<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_vector_comes_back_empty_with_its_capacity_and_only_as_its_type() {
        let mut b = Buffers::default();
        let mut v: Vec<u64> = b.take();
        assert_eq!(v.capacity(), 0);
        v.extend(0..1000);
        let cap = v.capacity();
        b.keep(v);
        assert_eq!(b.bytes(), cap * 8);
        // Another element type gets a new vector.
        assert_eq!(b.take::<u32>().capacity(), 0);
        let v: Vec<u64> = b.take();
        assert!(v.is_empty());
        assert_eq!(v.capacity(), cap);
        assert_eq!(b.bytes(), 0);
    }

    #[test]
    fn no_more_than_the_limit_is_kept() {
        let mut b = Buffers::default();
        b.keep(Vec::<u8>::with_capacity(KEPT_BYTES - 10));
        b.keep(Vec::<u8>::with_capacity(100));
        assert_eq!(b.bytes(), KEPT_BYTES - 10);
        assert_eq!(b.take::<u8>().capacity(), KEPT_BYTES - 10);
        assert_eq!(b.take::<u8>().capacity(), 0);
    }
}
