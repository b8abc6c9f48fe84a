//! The shared vocabulary of every solver and option (layer 1): named choices and statuses.
//!
//! Every enum whose values have a name in files, on the command line or in reports (cable
//! models, tension methods, couplings, motion patterns, materials, solver statuses, …) is
//! declared with [`named_enum!`], which gives it, in one place:
//!
//! - `name()` (the canonical text) and `ALL` (every value, in declaration order);
//! - [`std::fmt::Display`] (the name) and [`std::str::FromStr`] (the name or an alias,
//!   else an [`UnknownName`] that lists the accepted names);
//! - serde `Serialize`/`Deserialize` as the name.
//!
//! Statuses also implement [`SolverStatus`]: `is_success()` is true for exactly one value
//! (named `Converged` for iterative solvers, `Feasible` for tension distributions, `Ok` for
//! per-row report statuses), so generic code asks "did it work" the same way everywhere.
//! The variants shared between solvers mean the same thing in all of them:
//! `Infeasible` (no solution exists within the bounds/physics), `Singular` (a matrix lost
//! rank), `MaxIterations` (the iteration cap in the solver's settings was reached; the
//! result is the last iterate), `NotProgressing` (the iteration stalled away from a root),
//! `InvalidInput` (non-finite or out-of-domain input; nothing was solved).

use std::fmt;

#[doc(hidden)]
pub use serde as __serde;

/// A name that is none of an enum's names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named (e.g. `cable model`).
    pub kind: &'static str,
    /// The text given.
    pub got: String,
    /// The accepted names.
    pub expected: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown {} `{}` (expected one of: {})",
            self.kind,
            self.got,
            self.expected.join(", ")
        )
    }
}

impl std::error::Error for UnknownName {}

/// A solver or report status: exactly one value means success.
pub trait SolverStatus: Copy + Eq + fmt::Display {
    /// Whether this is the success value.
    fn is_success(self) -> bool;
}

/// Declares a field-less enum whose values have fixed names (see the [module docs](self)).
///
/// ```
/// cdpr::named_enum! {
///     /// A colour.
///     pub enum Colour: "colour" {
///         /// Red.
///         Red = "red" | "r",
///         /// Green.
///         Green = "green",
///     }
/// }
/// assert_eq!(Colour::Red.to_string(), "red");
/// assert_eq!("r".parse::<Colour>(), Ok(Colour::Red));
/// assert!("blue".parse::<Colour>().unwrap_err().to_string().contains("red, green"));
/// ```
/// With `success = Variant` after the kind, the enum also implements [`SolverStatus`].
#[macro_export]
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $kind:literal $(, success = $ok:ident)? {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal $(| $alias:literal)* ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];

            /// The accepted names (canonical ones; aliases are accepted by `parse` too).
            pub const NAMES: [&'static str; [$($text),+].len()] = [$($text),+];

            /// The canonical name (files, command line, reports).
            pub const fn name(self) -> &'static str {
                match self {
                    $( $name::$variant => $text ),+
                }
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $name {
            type Err = $crate::vocab::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $( $text $(| $alias)* => Ok($name::$variant), )+
                    _ => Err($crate::vocab::UnknownName {
                        kind: $kind,
                        got: s.to_string(),
                        expected: &$name::NAMES,
                    }),
                }
            }
        }

        impl $crate::vocab::__serde::Serialize for $name {
            fn serialize<S: $crate::vocab::__serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> $crate::vocab::__serde::Deserialize<'de> for $name {
            fn deserialize<D: $crate::vocab::__serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = <::std::borrow::Cow<'de, str> as $crate::vocab::__serde::Deserialize>::deserialize(d)?;
                text.parse().map_err($crate::vocab::__serde::de::Error::custom)
            }
        }

        $(
            impl $crate::vocab::SolverStatus for $name {
                fn is_success(self) -> bool {
                    self == $name::$ok
                }
            }
        )?
    };
}
