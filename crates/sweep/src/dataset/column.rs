//! A table's columns: their names and Parquet types, each with the function that takes its
//! value out of a row, and the view of a read row by column name.
//!
//! A table's row type lists its columns once ([`super::Record::columns`]); the Parquet
//! schema, the writer's column order and the readers' column names all come from that
//! list.

use parquet::record::{Field, List};

use crate::error::SweepError;

/// The Parquet type of a column, as pyarrow, polars and DuckDB read it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// `DOUBLE` (`float64`).
    Double,
    /// `INT32` (`int32`).
    Int32,
    /// `INT64` (`int64`).
    Int64,
    /// `BYTE_ARRAY (STRING)` (`string`).
    Utf8,
    /// `BOOLEAN` (`bool`).
    Boolean,
    /// A required three-level `LIST` of required doubles (`list<double>`).
    DoubleList,
    /// A required `LIST` of required `LIST`s of doubles, each `[re, im]`
    /// (`list<list<double>>`).
    PairList,
}

/// One value of one row, as its column holds it (`None`: null).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A [`ColumnType::Double`] value.
    Double(Option<f64>),
    /// A [`ColumnType::Int32`] value.
    Int32(Option<i32>),
    /// A [`ColumnType::Int64`] value.
    Int64(Option<i64>),
    /// A [`ColumnType::Utf8`] value.
    Utf8(Option<String>),
    /// A [`ColumnType::Boolean`] value.
    Boolean(Option<bool>),
    /// A [`ColumnType::DoubleList`] value.
    DoubleList(Vec<f64>),
    /// A [`ColumnType::PairList`] value.
    PairList(Vec<[f64; 2]>),
}

/// How a column's value is taken out of a row of type `R`.
pub type Getter<R> = Box<dyn Fn(&R) -> Value + Send + Sync>;

/// One column of a table of rows `R`: name, type, nullability and its getter.
pub struct Column<R> {
    /// The column name (what users select in SQL or pandas).
    pub name: String,
    /// The Parquet type.
    pub kind: ColumnType,
    /// `REQUIRED` (never null) or `OPTIONAL`.
    pub required: bool,
    /// The value of this column in a row.
    pub get: Getter<R>,
}

impl<R> Column<R> {
    /// A `REQUIRED` column.
    pub fn required(
        name: impl Into<String>,
        kind: ColumnType,
        get: impl Fn(&R) -> Value + Send + Sync + 'static,
    ) -> Column<R> {
        Column {
            name: name.into(),
            kind,
            required: true,
            get: Box::new(get),
        }
    }

    /// A `REQUIRED DOUBLE` column: the most common kind.
    pub fn double(
        name: impl Into<String>,
        get: impl Fn(&R) -> f64 + Send + Sync + 'static,
    ) -> Column<R> {
        Column::required(name, ColumnType::Double, move |r: &R| {
            Value::Double(Some(get(r)))
        })
    }

    /// An `OPTIONAL` (nullable) column.
    pub fn optional(
        name: impl Into<String>,
        kind: ColumnType,
        get: impl Fn(&R) -> Value + Send + Sync + 'static,
    ) -> Column<R> {
        Column {
            required: false,
            ..Column::required(name, kind, get)
        }
    }

    /// This column in a Parquet message type.
    fn schema_line(&self) -> String {
        let repetition = if self.required {
            "REQUIRED"
        } else {
            "OPTIONAL"
        };
        let name = &self.name;
        match self.kind {
            ColumnType::Double => format!("{repetition} DOUBLE {name};"),
            ColumnType::Int32 => format!("{repetition} INT32 {name};"),
            ColumnType::Int64 => format!("{repetition} INT64 {name};"),
            ColumnType::Utf8 => format!("{repetition} BYTE_ARRAY {name} (STRING);"),
            ColumnType::Boolean => format!("{repetition} BOOLEAN {name};"),
            ColumnType::DoubleList => format!(
                "{repetition} GROUP {name} (LIST) {{ REPEATED GROUP list {{ REQUIRED DOUBLE element; }} }}"
            ),
            ColumnType::PairList => format!(
                "{repetition} GROUP {name} (LIST) {{ REPEATED GROUP list {{ REQUIRED GROUP element (LIST) {{ REPEATED GROUP list {{ REQUIRED DOUBLE element; }} }} }} }}"
            ),
        }
    }
}

/// The Parquet message type `message <name> { … }` of `columns`, in their order.
pub fn message_type<R>(name: &str, columns: &[Column<R>]) -> String {
    let body: String = columns
        .iter()
        .map(|c| format!("\n  {}", c.schema_line()))
        .collect();
    format!("message {name} {{{body}\n}}")
}

/// One read row: its fields by column name, and where it came from (for errors).
pub struct Fields<'a> {
    pub(crate) fields: Vec<(&'a str, &'a Field)>,
    pub(crate) file: &'a std::path::Path,
}

impl Fields<'_> {
    fn get(&self, name: &str) -> Option<&Field> {
        self.fields
            .iter()
            .find(|(k, _)| *k == name)
            .map(|(_, v)| *v)
            .filter(|v| !matches!(v, Field::Null))
    }

    /// An error naming this row's file and the column.
    pub fn bad(&self, column: &str, problem: &str) -> SweepError {
        SweepError::Column {
            file: self.file.to_path_buf(),
            column: column.to_string(),
            problem: problem.to_string(),
        }
    }

    /// A value that must be there: `None` (null or absent) is an error naming `name`.
    fn present<T>(&self, name: &str, value: Option<T>) -> Result<T, SweepError> {
        value.ok_or_else(|| self.bad(name, "missing or null"))
    }

    /// A `DOUBLE` column (`None`: null or absent).
    pub fn f64(&self, name: &str) -> Result<Option<f64>, SweepError> {
        match self.get(name) {
            None => Ok(None),
            Some(Field::Double(v)) => Ok(Some(*v)),
            Some(_) => Err(self.bad(name, "not a DOUBLE")),
        }
    }

    /// A `DOUBLE` column that must be there.
    pub fn required_f64(&self, name: &str) -> Result<f64, SweepError> {
        self.present(name, self.f64(name)?)
    }

    /// An `INT32` or `INT64` column.
    pub fn i64(&self, name: &str) -> Result<Option<i64>, SweepError> {
        match self.get(name) {
            None => Ok(None),
            Some(Field::Int(v)) => Ok(Some(i64::from(*v))),
            Some(Field::Long(v)) => Ok(Some(*v)),
            Some(_) => Err(self.bad(name, "not an integer")),
        }
    }

    /// An integer column that must be there.
    pub fn required_i64(&self, name: &str) -> Result<i64, SweepError> {
        self.present(name, self.i64(name)?)
    }

    /// An `INT32` column (an `INT64` value in its range is accepted).
    pub fn i32(&self, name: &str) -> Result<Option<i32>, SweepError> {
        self.i64(name)?
            .map(|v| i32::try_from(v).map_err(|_| self.bad(name, "out of range")))
            .transpose()
    }

    /// A `STRING` column.
    pub fn str(&self, name: &str) -> Result<Option<String>, SweepError> {
        match self.get(name) {
            None => Ok(None),
            Some(Field::Str(s)) => Ok(Some(s.clone())),
            Some(_) => Err(self.bad(name, "not a STRING")),
        }
    }

    /// A `STRING` column that must be there.
    pub fn required_str(&self, name: &str) -> Result<String, SweepError> {
        self.present(name, self.str(name)?)
    }

    /// A `BOOLEAN` column that must be there.
    pub fn required_bool(&self, name: &str) -> Result<bool, SweepError> {
        match self.get(name) {
            Some(Field::Bool(b)) => Ok(*b),
            None => self.present(name, None),
            Some(_) => Err(self.bad(name, "not a BOOLEAN")),
        }
    }

    fn doubles(&self, name: &str, list: &List) -> Result<Vec<f64>, SweepError> {
        list.elements()
            .iter()
            .map(|e| match e {
                Field::Double(v) => Ok(*v),
                _ => Err(self.bad(name, "not a list of DOUBLE")),
            })
            .collect()
    }

    /// A `list<double>` column (an absent one is empty).
    pub fn double_list(&self, name: &str) -> Result<Vec<f64>, SweepError> {
        match self.get(name) {
            None => Ok(Vec::new()),
            Some(Field::ListInternal(list)) => self.doubles(name, list),
            Some(_) => Err(self.bad(name, "not a list")),
        }
    }

    /// A `list<list<double>>` column of `[re, im]` pairs (an absent one is empty).
    pub fn pair_list(&self, name: &str) -> Result<Vec<[f64; 2]>, SweepError> {
        let Some(field) = self.get(name) else {
            return Ok(Vec::new());
        };
        let Field::ListInternal(outer) = field else {
            return Err(self.bad(name, "not a list"));
        };
        outer
            .elements()
            .iter()
            .map(|e| match e {
                Field::ListInternal(inner) => match self.doubles(name, inner)?[..] {
                    [re, im] => Ok([re, im]),
                    _ => Err(self.bad(name, "an element is not a [re, im] pair")),
                },
                _ => Err(self.bad(name, "not a list of lists")),
            })
            .collect()
    }
}
