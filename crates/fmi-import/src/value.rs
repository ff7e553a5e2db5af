//! A value of any FMI 2.0 or FMI 3.0 variable, exact, and the one check of what a variable can hold that every
//! way into an FMU goes through (a value parsed from text, a number from an input file, a value set by a
//! connection): an Integer holds the whole numbers of its exact type (FMI 2.0's Integer and Enumeration: 32 bits;
//! FMI 3.0's Int8 to UInt64, Enumeration as Int64), a Boolean `0`, `1`, `true`, `false` (`True`, `False`) and
//! nothing else, a Binary an even number of hex digits.

use std::fmt::Write;

use crate::description::{Fmi3Type, ScalarVariable, VarType};

/// A value of one variable. Every integer type is an [`i128`], which holds each of them exactly (a UInt64's
/// 18446744073709551615 and an Int64's -9223372036854775808 alike); Float32 is a Real (every f32 is an f64).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// An FMI 2.0 Real, an FMI 3.0 Float64 or Float32.
    Real(f64),
    /// An integer of any width, or an enumeration's item.
    Integer(i128),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
    /// An FMI 3.0 Binary.
    Binary(Vec<u8>),
}

impl Value {
    /// The master's type of this value (a Binary counts as a String, as [`Fmi3Type::var_type`] says).
    pub fn var_type(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
            Value::String(_) | Value::Binary(_) => VarType::String,
        }
    }

    /// The value as a number (a Boolean 0 or 1, an integer rounded to the nearest f64 beyond 2^53); a String or
    /// a Binary is NaN.
    pub fn as_f64(&self) -> f64 {
        match self {
            Value::Real(x) => *x,
            Value::Integer(i) => *i as f64,
            Value::Boolean(b) => *b as u8 as f64,
            Value::String(_) | Value::Binary(_) => f64::NAN,
        }
    }

    /// Appends the value as a CSV cell writes it: a Real's shortest round-trip digits, an integer's exact
    /// digits, a Boolean as 0 or 1, a Binary as lowercase hex digits (as the Reference FMUs' files write them), a
    /// String as it is, in double quotes only where it holds a comma, a quote (doubled) or a line break (RFC
    /// 4180).
    pub fn write_cell(&self, out: &mut String) {
        match self {
            Value::Real(x) => {
                let _ = write!(out, "{x:?}");
            }
            Value::Integer(i) => {
                let _ = write!(out, "{i}");
            }
            Value::Boolean(b) => out.push(if *b { '1' } else { '0' }),
            Value::String(text) if text.contains([',', '"', '\n', '\r']) => {
                out.push('"');
                out.push_str(&text.replace('"', "\"\""));
                out.push('"');
            }
            Value::String(text) => out.push_str(text),
            Value::Binary(bytes) => {
                for b in bytes {
                    let _ = write!(out, "{b:02x}");
                }
            }
        }
    }
}

/// Parses hex digits (two per byte, an optional `0x`) as a Binary's bytes.
pub fn parse_hex(text: &str) -> Option<Vec<u8>> {
    let digits = text.trim();
    let digits = digits.strip_prefix("0x").unwrap_or(digits);
    if !digits.len().is_multiple_of(2) || !digits.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    (0..digits.len()).step_by(2).map(|k| u8::from_str_radix(&digits[k..k + 2], 16).ok()).collect()
}

/// What a variable's type is and holds, as the standard names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A Real (FMI 2.0), Float64 or Float32 (FMI 3.0): its type's name.
    Real(&'static str),
    /// An integer type or an enumeration: its name and the whole numbers it holds, from `min` to `max`.
    Integer {
        /// The type's name as its standard writes it (`Integer`, `Enumeration`, `UInt64`, …).
        name: &'static str,
        /// The smallest value it holds.
        min: i128,
        /// The largest value it holds.
        max: i128,
    },
    /// A Boolean.
    Boolean,
    /// A String.
    String,
    /// An FMI 3.0 Binary.
    Binary,
    /// An FMI 3.0 Clock, which has no value a master reads or writes between its ticks.
    Clock,
}

impl Kind {
    /// The kind of `var`, by its exact type.
    pub fn of(var: &ScalarVariable) -> Kind {
        let integer = |name, min: i128, max: i128| Kind::Integer { name, min, max };
        match var.fmi3.map(|e| e.ty) {
            None => match var.var_type {
                VarType::Real => Kind::Real("Real"),
                VarType::Integer if var.enumeration => integer("Enumeration", i32::MIN.into(), i32::MAX.into()),
                VarType::Integer => integer("Integer", i32::MIN.into(), i32::MAX.into()),
                VarType::Boolean => Kind::Boolean,
                VarType::String => Kind::String,
            },
            Some(ty) => match ty {
                Fmi3Type::Float64 | Fmi3Type::Float32 => Kind::Real(ty.name()),
                Fmi3Type::Int8 => integer(ty.name(), i8::MIN.into(), i8::MAX.into()),
                Fmi3Type::UInt8 => integer(ty.name(), 0, u8::MAX.into()),
                Fmi3Type::Int16 => integer(ty.name(), i16::MIN.into(), i16::MAX.into()),
                Fmi3Type::UInt16 => integer(ty.name(), 0, u16::MAX.into()),
                Fmi3Type::Int32 => integer(ty.name(), i32::MIN.into(), i32::MAX.into()),
                Fmi3Type::UInt32 => integer(ty.name(), 0, u32::MAX.into()),
                Fmi3Type::Int64 | Fmi3Type::Enumeration => integer(ty.name(), i64::MIN.into(), i64::MAX.into()),
                Fmi3Type::UInt64 => integer(ty.name(), 0, u64::MAX.into()),
                Fmi3Type::Boolean => Kind::Boolean,
                Fmi3Type::String => Kind::String,
                Fmi3Type::Binary => Kind::Binary,
                Fmi3Type::Clock => Kind::Clock,
            },
        }
    }

    /// What a value of this kind is, for a message: "a UInt8 (a whole number from 0 to 255)".
    pub fn described(self) -> String {
        let article = |name: &str| if name.starts_with(['A', 'E', 'I', 'O']) { "an" } else { "a" };
        match self {
            Kind::Real(name) => format!("{} {name} (a number)", article(name)),
            Kind::Integer { name, min, max } => {
                format!("{} {name} (a whole number from {min} to {max})", article(name))
            }
            Kind::Boolean => "a Boolean (0, 1, true or false)".to_owned(),
            Kind::String => "a String".to_owned(),
            Kind::Binary => "a Binary (hex digits, two per byte)".to_owned(),
            Kind::Clock => "a Clock (no value to read or write)".to_owned(),
        }
    }

    /// Whether `value` is one of this kind's: of its type and, for an integer, within its range.
    pub fn holds(self, value: &Value) -> bool {
        match (self, value) {
            (Kind::Real(_), Value::Real(_)) | (Kind::Boolean, Value::Boolean(_)) => true,
            (Kind::String, Value::String(_)) | (Kind::Binary, Value::Binary(_)) => true,
            (Kind::Integer { min, max, .. }, Value::Integer(i)) => (min..=max).contains(i),
            _ => false,
        }
    }

    /// `number` as this kind's value, where it is one exactly: a whole number within an integer's range, 0 or 1
    /// for a Boolean, any number for a Real; `None` otherwise (and for a String, a Binary, a Clock).
    pub fn from_number(self, number: f64) -> Option<Value> {
        let value = match self {
            Kind::Real(_) => Value::Real(number),
            Kind::Integer { .. } if number.fract() == 0.0 && number.is_finite() => Value::Integer(number as i128),
            Kind::Boolean if number == 0.0 || number == 1.0 => Value::Boolean(number == 1.0),
            _ => return None,
        };
        Some(value).filter(|v| self.holds(v))
    }

    /// Parses `text` as this kind's value: a Real's number, an integer's exact decimal digits within its range,
    /// a Boolean's `0`/`1`/`true`/`false`/`True`/`False`, a Binary's hex digits, a String as written (not
    /// trimmed); `None` where the text is not one.
    pub fn parse(self, text: &str) -> Option<Value> {
        let t = text.trim();
        let value = match self {
            Kind::Real(_) => Value::Real(t.parse().ok()?),
            Kind::Integer { .. } => Value::Integer(t.strip_prefix('+').unwrap_or(t).parse().ok()?),
            Kind::Boolean => Value::Boolean(match t {
                "true" | "True" | "1" => true,
                "false" | "False" | "0" => false,
                _ => return None,
            }),
            Kind::String => Value::String(text.to_owned()),
            Kind::Binary => Value::Binary(parse_hex(t)?),
            Kind::Clock => return None,
        };
        Some(value).filter(|v| self.holds(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::Fmi3Scalar;

    fn fmi3(ty: Fmi3Type) -> ScalarVariable {
        let fmi3 = Fmi3Scalar { value_reference: 1, element: 0, len: 1, ty };
        ScalarVariable { name: "v".into(), var_type: ty.var_type(), fmi3: Some(fmi3), ..fmi2(VarType::Integer) }
    }

    fn fmi2(var_type: VarType) -> ScalarVariable {
        ScalarVariable {
            name: "v".into(),
            value_reference: 0,
            causality: fmi2_sys::scalar::Causality::Input,
            variability: fmi2_sys::scalar::Variability::Discrete,
            initial: None,
            var_type,
            start: None,
            unit: None,
            derivative_of: None,
            description: None,
            fmi3: None,
            enumeration: false,
            declared_type: None,
            structural: false,
        }
    }

    #[test]
    fn every_integer_width_is_exact_at_both_ends_and_refused_one_beyond() {
        for (ty, min, max) in [
            (Fmi3Type::Int8, -128i128, 127i128),
            (Fmi3Type::UInt8, 0, 255),
            (Fmi3Type::Int16, -32768, 32767),
            (Fmi3Type::UInt16, 0, 65535),
            (Fmi3Type::Int32, -2147483648, 2147483647),
            (Fmi3Type::UInt32, 0, 4294967295),
            (Fmi3Type::Int64, -9223372036854775808, 9223372036854775807),
            (Fmi3Type::UInt64, 0, 18446744073709551615),
        ] {
            let kind = Kind::of(&fmi3(ty));
            assert_eq!(kind.parse(&min.to_string()), Some(Value::Integer(min)), "{ty:?}");
            assert_eq!(kind.parse(&max.to_string()), Some(Value::Integer(max)), "{ty:?}");
            assert_eq!(kind.parse(&(min - 1).to_string()), None, "{ty:?}");
            assert_eq!(kind.parse(&(max + 1).to_string()), None, "{ty:?}");
            assert!(kind.described().contains(&format!("from {min} to {max}")), "{}", kind.described());
        }
        let integer = Kind::of(&fmi2(VarType::Integer));
        assert_eq!(integer.parse("2500000000"), None, "an FMI 2.0 Integer is 32 bits");
        assert_eq!(integer.parse("1.5"), None);
        assert_eq!(integer.from_number(-1.5), None);
        assert_eq!(integer.from_number(2.5e9), None);
        assert_eq!(integer.from_number(-7.0), Some(Value::Integer(-7)));
        assert_eq!(integer.described(), "an Integer (a whole number from -2147483648 to 2147483647)");
    }

    #[test]
    fn booleans_are_zero_one_true_false_and_nothing_else() {
        let kind = Kind::of(&fmi2(VarType::Boolean));
        for (text, value) in [("1", true), ("true", true), ("True", true), ("0", false), ("false", false)] {
            assert_eq!(kind.parse(text), Some(Value::Boolean(value)), "{text}");
        }
        for text in ["0.3", "2", "yes", "TRUE", ""] {
            assert_eq!(kind.parse(text), None, "{text}");
        }
        assert_eq!(kind.from_number(0.3), None);
        assert_eq!(kind.from_number(1.0), Some(Value::Boolean(true)));
    }

    #[test]
    fn cells_are_written_exactly() {
        let cell = |v: Value| {
            let mut s = String::new();
            v.write_cell(&mut s);
            s
        };
        assert_eq!(cell(Value::Integer(18446744073709551615)), "18446744073709551615");
        assert_eq!(cell(Value::Integer(-9223372036854775808)), "-9223372036854775808");
        assert_eq!(cell(Value::Real(0.1)), "0.1");
        assert_eq!(cell(Value::Boolean(true)), "1");
        assert_eq!(cell(Value::String("say \"hi\", twice".into())), "\"say \"\"hi\"\", twice\"");
        assert_eq!(cell(Value::String("Set me!".into())), "Set me!");
        assert_eq!(cell(Value::Binary(vec![0x66, 0x0f, 0xff])), "660fff");
        let binary = Kind::of(&fmi3(Fmi3Type::Binary));
        assert_eq!(binary.parse("660fff"), Some(Value::Binary(vec![0x66, 0x0f, 0xff])));
        assert_eq!(binary.parse("0x66"), Some(Value::Binary(vec![0x66])));
        assert_eq!(binary.parse("6"), None);
        assert_eq!(binary.parse("zz"), None);
    }
}
