//! Tables as CSV: a header row of column names, then one row per entry,
//! numbers in their shortest round-trip form (`NaN`, `inf`, `-inf` for
//! non-finite values). Column names are identifiers (no quoting needed).

use super::Table;

/// Format a float for CSV: shortest round-trip form, exponent for very
/// large or small magnitudes (`NaN`, `inf` for non-finite values).
pub fn fmt_csv(x: f64) -> String {
    format!("{x:?}")
}

/// A table as CSV bytes.
pub fn table_csv(t: &Table) -> Vec<u8> {
    let mut s = String::new();
    let header: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
    s.push_str(&header.join(","));
    s.push('\n');
    for i in 0..t.rows() {
        for (j, c) in t.columns.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            s.push_str(&fmt_csv(c.values[i]));
        }
        s.push('\n');
    }
    s.into_bytes()
}

/// The header and the columns of a CSV table as [`table_csv`] writes it.
/// The error names the line and what is wrong.
pub fn csv_columns(bytes: &[u8]) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("not text: {e}"))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or("empty file (no header row)")?
        .split(',')
        .map(str::to_string)
        .collect();
    let mut columns = vec![Vec::new(); header.len()];
    for (k, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != header.len() {
            return Err(format!(
                "line {}: {} fields, the header has {}",
                k + 2,
                fields.len(),
                header.len()
            ));
        }
        for (c, f) in columns.iter_mut().zip(fields) {
            c.push(
                f.parse()
                    .map_err(|_| format!("line {}: bad number {f:?}", k + 2))?,
            );
        }
    }
    Ok((header, columns))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::TableKind;

    #[test]
    fn header_and_exact_numbers() {
        let t = Table::new(
            TableKind::StructureFactor,
            vec![
                vec![0.1, 1e-300, f64::NAN],
                vec![1.0, f64::INFINITY, -0.0],
                vec![-f64::INFINITY, 2.5e300, 3.0],
            ],
        );
        let b = table_csv(&t);
        assert_eq!(
            String::from_utf8(b.clone()).unwrap(),
            "k,s,stderr\n0.1,1.0,-inf\n1e-300,inf,2.5e300\nNaN,-0.0,3.0\n"
        );
        let (header, cols) = csv_columns(&b).unwrap();
        assert_eq!(header, ["k", "s", "stderr"]);
        for (c, back) in t.columns.iter().zip(&cols) {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&c.values), bits(back));
        }
    }

    #[test]
    fn broken_files_are_errors() {
        assert!(csv_columns(b"").unwrap_err().contains("header"));
        assert!(csv_columns(b"a,b\n1,2\n3\n")
            .unwrap_err()
            .contains("line 3: 1 fields"));
        assert!(csv_columns(b"a,b\n1,x\n")
            .unwrap_err()
            .contains("bad number"));
        assert!(csv_columns(&[0xff, 0xfe]).unwrap_err().contains("not text"));
    }
}
