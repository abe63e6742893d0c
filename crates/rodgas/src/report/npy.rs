//! Tables as NumPy `.npy` files (format version 1.0): a C-order,
//! little-endian float64 array of shape (rows, columns), the columns in the
//! table's order (`numpy.load` reads it).

use super::Table;

/// The header of a `.npy` v1.0 file for a float64 array of shape (rows,
/// cols): magic, version, header length, then the dict padded with spaces
/// so that the data start at a multiple of 64 bytes, ending in a newline.
pub fn npy_header(rows: usize, cols: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + dict.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    let header_len = total - 10;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header_len as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

/// A table as `.npy` bytes: float64 array rows x columns.
pub fn table_npy(t: &Table) -> Vec<u8> {
    let (rows, cols) = (t.rows(), t.columns.len());
    let mut out = npy_header(rows, cols);
    out.reserve(rows * cols * 8);
    for i in 0..rows {
        for c in &t.columns {
            out.extend_from_slice(&c.values[i].to_le_bytes());
        }
    }
    out
}

/// Parse a `.npy` v1.0 header of a 2-D little-endian float64 C-order array:
/// (shape, offset of the data). The error says what is wrong.
pub fn parse_npy_header(bytes: &[u8]) -> Result<((usize, usize), usize), String> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err("bad magic (not a .npy file)".into());
    }
    if bytes[6] != 1 || bytes[7] != 0 {
        return Err(format!("version {}.{} (expected 1.0)", bytes[6], bytes[7]));
    }
    let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let end = 10 + hl;
    if end & 63 != 0 || bytes.len() < end || bytes[end - 1] != b'\n' {
        return Err("header not padded to 64 bytes with a final newline".into());
    }
    let dict = std::str::from_utf8(&bytes[10..end])
        .map_err(|e| format!("header is not text: {e}"))?
        .trim_end();
    if !dict.contains("'descr': '<f8'") || !dict.contains("'fortran_order': False") {
        return Err(format!("unexpected header {dict}"));
    }
    let shape = dict
        .split("'shape': (")
        .nth(1)
        .and_then(|r| r.split(')').next())
        .ok_or_else(|| format!("no shape in {dict}"))?;
    let dims: Vec<usize> = shape
        .split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .map(|x| x.parse().map_err(|_| format!("bad shape ({shape})")))
        .collect::<Result<_, _>>()?;
    match dims[..] {
        [rows, cols] => Ok(((rows, cols), end)),
        _ => Err(format!("shape ({shape}) is not 2-D")),
    }
}

/// The columns of a `.npy` file holding a (rows, cols) float64 array.
pub fn npy_columns(bytes: &[u8]) -> Result<Vec<Vec<f64>>, String> {
    let ((rows, cols), off) = parse_npy_header(bytes)?;
    let want = rows
        .checked_mul(cols)
        .and_then(|x| x.checked_mul(8))
        .ok_or_else(|| format!("shape ({rows}, {cols}) is too large"))?;
    let data = &bytes[off..];
    if data.len() != want {
        return Err(format!(
            "{} data bytes for shape ({rows}, {cols}), expected {want}",
            data.len()
        ));
    }
    let mut columns = vec![Vec::with_capacity(rows); cols];
    for (i, chunk) in data.chunks_exact(8).enumerate() {
        let x = f64::from_le_bytes(chunk.try_into().expect("chunks of 8 bytes"));
        columns[i % cols].push(x);
    }
    Ok(columns)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::TableKind;

    #[test]
    fn header_is_aligned_and_parses() {
        for (r, c) in [(0, 0), (3, 2), (123456789, 17)] {
            let h = npy_header(r, c);
            assert_eq!(h.len() % 64, 0);
            let (shape, off) = parse_npy_header(&h).unwrap();
            assert_eq!(shape, (r, c));
            assert_eq!(off, h.len());
        }
    }

    #[test]
    fn data_are_row_major_and_read_back() {
        let t = Table::new(
            TableKind::StructureFactor,
            vec![vec![1.0, 2.0], vec![3.0, 4.0], vec![f64::NAN, -0.0]],
        );
        let b = table_npy(&t);
        let (_, off) = parse_npy_header(&b).unwrap();
        let vals: Vec<f64> = b[off..]
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!((vals[0], vals[1], vals[3], vals[4]), (1.0, 3.0, 2.0, 4.0));
        assert!(vals[2].is_nan() && vals[5].to_bits() == (-0.0f64).to_bits());
        let cols = npy_columns(&b).unwrap();
        for (c, back) in t.columns.iter().zip(&cols) {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&c.values), bits(back));
        }
    }

    #[test]
    fn broken_files_are_errors() {
        let t = Table::new(TableKind::SpacingPdf, vec![vec![1.0]; 3]);
        let b = table_npy(&t);
        assert!(npy_columns(&b[..b.len() - 1])
            .unwrap_err()
            .contains("data bytes"));
        assert!(npy_columns(&b[..20]).is_err());
        assert!(npy_columns(b"not numpy").unwrap_err().contains("magic"));
        let mut v2 = b.clone();
        v2[6] = 2;
        assert!(npy_columns(&v2).unwrap_err().contains("version"));
        let huge = npy_header(usize::MAX / 4, 5);
        assert!(npy_columns(&huge).is_err());
        assert!(npy_columns(&[]).is_err());
    }
}
