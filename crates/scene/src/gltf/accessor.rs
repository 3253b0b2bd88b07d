//! glTF accessors read by hand, every offset, stride and count checked against the buffer,
//! so that no file makes the loader panic, read past a declared length or allocate more than
//! it holds.
//!
//! - **Component types** ([`Kind`]): `FLOAT`, and the integer types that glTF 2.0 and
//!   `KHR_mesh_quantization` allow for each attribute: `BYTE`, `UNSIGNED_BYTE`, `SHORT`,
//!   `UNSIGNED_SHORT`, normalized (glTF's decoding: `c/255` and `c/65535` unsigned,
//!   `max(c/127, −1)` and `max(c/32767, −1)` signed) or not (the integer's value).
//! - **byteStride**: elements `byteStride` apart (tightly packed without one).
//! - **Sparse accessors**: the base (the bufferView's elements, or zeros without one) with
//!   `sparse.count` elements replaced at the indices given. An accessor without a
//!   bufferView holds no bytes for its `count`, so its count is limited by the bytes the
//!   file's buffers hold ([`unbacked_limit`]): no small file makes a huge allocation.

use ::gltf::accessor::sparse::IndexType;
use ::gltf::accessor::{DataType, Dimensions};

/// Which component types an attribute may use (glTF 2.0 with `KHR_mesh_quantization`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// Float, or any of the four small integer types, normalized or not: `POSITION`,
    /// `TEXCOORD_n`, instancing `TRANSLATION` and `SCALE`.
    Quantized,
    /// Float, or normalized `BYTE`/`SHORT`: `NORMAL`, `TANGENT`, instancing `ROTATION`,
    /// morph-target normal and tangent deltas.
    Unit,
    /// Float, or `BYTE`/`SHORT` normalized or not: morph-target position deltas.
    SignedQuantized,
    /// Float, or normalized `UNSIGNED_BYTE`/`UNSIGNED_SHORT`: `COLOR_n`.
    Color,
}

impl Kind {
    fn allows(self, t: DataType, normalized: bool) -> bool {
        use DataType::*;
        match (self, t) {
            (_, F32) => true,
            (Kind::Quantized, I8 | U8 | I16 | U16) => true,
            (Kind::Unit, I8 | I16) => normalized,
            (Kind::SignedQuantized, I8 | I16) => true,
            (Kind::Color, U8 | U16) => normalized,
            _ => false,
        }
    }

    fn expected(self) -> &'static str {
        match self {
            Kind::Quantized => "FLOAT, or BYTE, UNSIGNED_BYTE, SHORT, UNSIGNED_SHORT (KHR_mesh_quantization)",
            Kind::Unit => "FLOAT, or normalized BYTE or SHORT",
            Kind::SignedQuantized => "FLOAT, BYTE or SHORT",
            Kind::Color => "FLOAT, or normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
        }
    }
}

/// How one component is decoded, and its size in bytes.
type Decode<T> = (usize, fn(&[u8]) -> T);

fn float_decoder(t: DataType, normalized: bool) -> Option<Decode<f32>> {
    use DataType::*;
    Some(match (t, normalized) {
        (F32, _) => (4, |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (U8, true) => (1, |b| b[0] as f32 / 255.0),
        (U8, false) => (1, |b| b[0] as f32),
        (I8, true) => (1, |b| (b[0] as i8 as f32 / 127.0).max(-1.0)),
        (I8, false) => (1, |b| b[0] as i8 as f32),
        (U16, true) => (2, |b| u16::from_le_bytes([b[0], b[1]]) as f32 / 65535.0),
        (U16, false) => (2, |b| u16::from_le_bytes([b[0], b[1]]) as f32),
        (I16, true) => (2, |b| (i16::from_le_bytes([b[0], b[1]]) as f32 / 32767.0).max(-1.0)),
        (I16, false) => (2, |b| i16::from_le_bytes([b[0], b[1]]) as f32),
        _ => return None,
    })
}

fn index_decoder(t: DataType) -> Option<Decode<u32>> {
    Some(match t {
        DataType::U8 => (1, |b| b[0] as u32),
        DataType::U16 => (2, |b| u16::from_le_bytes([b[0], b[1]]) as u32),
        DataType::U32 => (4, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        _ => return None,
    })
}

/// The most elements an accessor without a bufferView may declare: as many as the file's
/// buffers hold bytes (every real file holds at least a byte per vertex somewhere: an
/// accessor with a bufferView cannot hold more elements than its buffer has bytes), and at
/// least 65 536.
pub(super) fn unbacked_limit(buffers: &[Vec<u8>]) -> usize {
    buffers.iter().map(Vec::len).sum::<usize>().max(1 << 16)
}

/// The bytes of `count` elements of `size` bytes, `stride` apart (`None`: packed), starting
/// `offset` bytes into `view`, all checked to lie in the view and the view in its buffer.
fn view_bytes<'b>(
    view: &::gltf::buffer::View,
    buffers: &'b [Vec<u8>],
    offset: usize,
    count: usize,
    size: usize,
    stride: Option<usize>,
) -> Result<(&'b [u8], usize), String> {
    let data = buffers.get(view.buffer().index()).ok_or("its bufferView's buffer does not exist")?;
    let stride = stride.unwrap_or(size);
    if stride < size {
        return Err(format!("its byteStride {stride} is smaller than an element ({size} bytes)"));
    }
    let view_end = view.offset().checked_add(view.length()).filter(|&e| e <= data.len());
    let view_end = view_end.ok_or("its bufferView lies outside its buffer")?;
    let start = view.offset().checked_add(offset).ok_or("offset overflows")?;
    let end = match count {
        0 => start,
        c => (c - 1)
            .checked_mul(stride)
            .and_then(|x| x.checked_add(size))
            .and_then(|x| x.checked_add(start))
            .ok_or("size overflows")?,
    };
    if end > view_end {
        return Err(format!(
            "{count} elements of {size} bytes, {stride} apart, do not fit in its bufferView"
        ));
    }
    Ok((&data[start..end], stride))
}

/// `N` components per element, each decoded by `decode`: the bufferView's elements (zeros
/// without one), then the sparse substitutions.
fn read_elements<T: Copy + Default, const N: usize>(
    acc: &::gltf::Accessor,
    buffers: &[Vec<u8>],
    (component, decode): Decode<T>,
) -> Result<Vec<[T; N]>, String> {
    let size = component * N;
    let count = acc.count();
    let decode_at = |bytes: &[u8]| -> [T; N] { std::array::from_fn(|c| decode(&bytes[c * component..])) };
    let mut out = match acc.view() {
        Some(view) => {
            let (bytes, stride) = view_bytes(&view, buffers, acc.offset(), count, size, view.stride())?;
            (0..count).map(|i| decode_at(&bytes[i * stride..])).collect()
        }
        None => {
            if acc.sparse().is_none() {
                return Err("an accessor needs a bufferView or sparse values".into());
            }
            let limit = unbacked_limit(buffers);
            if count > limit {
                return Err(format!(
                    "its count {count} without a bufferView is more than the file's buffers could \
                     describe ({limit})"
                ));
            }
            vec![[T::default(); N]; count]
        }
    };
    if let Some(sparse) = acc.sparse() {
        let n = sparse.count();
        if n > count {
            return Err(format!("sparse.count {n} is more than the accessor's count {count}"));
        }
        let indices = sparse.indices();
        let decode_index: Decode<u32> = match indices.index_type() {
            IndexType::U8 => index_decoder(DataType::U8),
            IndexType::U16 => index_decoder(DataType::U16),
            IndexType::U32 => index_decoder(DataType::U32),
        }
        .ok_or("sparse.indices: not an index type")?;
        let (index_bytes, _) =
            view_bytes(&indices.view(), buffers, indices.offset(), n, decode_index.0, None)
                .map_err(|m| format!("sparse.indices: {m}"))?;
        let values = sparse.values();
        let (value_bytes, _) = view_bytes(&values.view(), buffers, values.offset(), n, size, None)
            .map_err(|m| format!("sparse.values: {m}"))?;
        for k in 0..n {
            let i = (decode_index.1)(&index_bytes[k * decode_index.0..]) as usize;
            let slot = out.get_mut(i).ok_or_else(|| {
                format!("sparse.indices[{k}] = {i} is not below the accessor's count {count}")
            })?;
            *slot = decode_at(&value_bytes[k * size..]);
        }
    }
    Ok(out)
}

fn dimensions(n: usize) -> Dimensions {
    match n {
        1 => Dimensions::Scalar,
        2 => Dimensions::Vec2,
        3 => Dimensions::Vec3,
        _ => Dimensions::Vec4,
    }
}

/// `N`-component vectors of an attribute of kind `kind`, decoded to floats; every value
/// finite.
pub(super) fn read_floats<const N: usize>(
    acc: &::gltf::Accessor,
    buffers: &[Vec<u8>],
    kind: Kind,
) -> Result<Vec<[f32; N]>, String> {
    if acc.dimensions() != dimensions(N) {
        return Err(format!("must be {:?}, not {:?}", dimensions(N), acc.dimensions()));
    }
    let (t, normalized) = (acc.data_type(), acc.normalized());
    let decode = float_decoder(t, normalized).filter(|_| kind.allows(t, normalized)).ok_or_else(|| {
        let how = if normalized { "normalized " } else { "" };
        format!("component type {how}{t:?} is not allowed here (expected {})", kind.expected())
    })?;
    let out = read_elements::<f32, N>(acc, buffers, decode)?;
    if let Some((i, v)) = out.iter().enumerate().find(|(_, v)| v.iter().any(|x| !x.is_finite())) {
        return Err(format!("element {i} is not finite ({v:?})"));
    }
    Ok(out)
}

/// Scalar `u8`, `u16` or `u32` indices.
pub(super) fn read_indices(acc: &::gltf::Accessor, buffers: &[Vec<u8>]) -> Result<Vec<u32>, String> {
    if acc.dimensions() != Dimensions::Scalar {
        return Err(format!("must be SCALAR, not {:?}", acc.dimensions()));
    }
    let t = acc.data_type();
    let decode = index_decoder(t)
        .ok_or_else(|| format!("component type {t:?} is not an index type (u8, u16, u32)"))?;
    Ok(read_elements::<u32, 1>(acc, buffers, decode)?.into_iter().map(|[i]| i).collect())
}
