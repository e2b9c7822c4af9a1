//! Numbers of a query's answer. JSON has no NaN or infinity and serde_json writes `null` for
//! them, which a reader takes for "no value" (a point of 1e300 came back as
//! `"distance": null, "inside": true`). Every number of an answer is made here, and a
//! non-finite one is an error naming the answer's field instead.

use serde_json::Value;

use crate::error::IoError;

/// Makes the numbers of one query's answer, refusing non-finite ones.
pub(crate) struct Answer<'a> {
    /// The query's file, for the error.
    pub(crate) source: &'a str,
}

impl Answer<'_> {
    /// A JSON number, or an error naming `field`.
    pub(crate) fn number(&self, field: &str, x: f64) -> Result<Value, IoError> {
        if x.is_finite() {
            Ok(Value::from(x))
        } else {
            Err(IoError::Invalid {
                file: self.source.into(),
                field: field.into(),
                message: format!(
                    "the answer is {x}, not a finite number: the input is beyond what this \
                     query can answer in f64 (see the bounds in docs/cones.md)"
                ),
            })
        }
    }

    /// Nothing, or the error of [`Answer::number`] for the first non-finite of `xs`.
    pub(crate) fn finite(
        &self,
        field: &str,
        xs: impl IntoIterator<Item = f64>,
    ) -> Result<(), IoError> {
        for x in xs {
            self.number(field, x)?;
        }
        Ok(())
    }

    /// A JSON array of numbers, or an error naming `field`.
    pub(crate) fn numbers(
        &self,
        field: &str,
        xs: impl IntoIterator<Item = f64>,
    ) -> Result<Value, IoError> {
        xs.into_iter()
            .map(|x| self.number(field, x))
            .collect::<Result<Vec<_>, _>>()
            .map(Value::Array)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_numbers_are_errors_naming_the_field() {
        let answer = Answer { source: "q.json" };
        assert_eq!(answer.number("distance", 1.5).unwrap(), Value::from(1.5));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = answer.numbers("nearest", [0.0, bad]).unwrap_err();
            assert!(matches!(&e, IoError::Invalid { field, .. } if field == "nearest"));
            assert!(e.to_string().starts_with("q.json: nearest: "), "{e}");
        }
    }
}
