//! `sweep.parquet`: the table of `sweep.csv` with typed columns (text, 64-bit integers and
//! floats, booleans; empty cells are nulls), for pandas, polars and Arrow users.

use crate::table::{Cells, Table};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use std::io;
use std::path::Path;
use std::sync::Arc;

/// Writes `table` to `path` as Parquet (one row group, atomically: a temporary file, then a
/// rename).
pub fn write_parquet(path: &Path, table: &Table) -> io::Result<()> {
    let mut fields = Vec::with_capacity(table.columns.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(table.columns.len());
    for column in &table.columns {
        let (kind, array): (DataType, ArrayRef) = match &column.cells {
            Cells::Text(c) => (DataType::Utf8, Arc::new(StringArray::from(c.clone()))),
            Cells::Integer(c) => (DataType::Int64, Arc::new(Int64Array::from(c.clone()))),
            Cells::Number(c) => (DataType::Float64, Arc::new(Float64Array::from(c.clone()))),
            Cells::Bool(c) => (DataType::Boolean, Arc::new(BooleanArray::from(c.clone()))),
        };
        fields.push(Field::new(&column.name, kind, true));
        arrays.push(array);
    }
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(Arc::clone(&schema), arrays).map_err(io::Error::other)?;
    let mut bytes = Vec::new();
    let mut writer = ArrowWriter::try_new(&mut bytes, schema, None).map_err(io::Error::other)?;
    writer.write(&batch).map_err(io::Error::other)?;
    writer.close().map_err(io::Error::other)?;
    crate::csv::write_atomic(path, &bytes)
}
