//! Named choices: the library's enums that users pick by name (an algorithm, a pattern kind, a kind
//! of witness point), each with one name that is printed, parsed and serialised, so that the
//! command line, Python and a web page spell them the same way.

use std::fmt;

/// A name that is none of a choice's names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named: `"algorithm"`, `"pattern"`, ...
    pub what: &'static str,
    /// The name given.
    pub given: String,
    /// The names there are.
    pub expected: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The name is the caller's input, possibly a whole file's worth: quoted in part.
        let given = crate::text::quoted(&self.given);
        write!(f, "unknown {} '{given}' (expected one of: {})", self.what, self.expected.join(", "))
    }
}

impl std::error::Error for UnknownName {}

/// An enum of named unit variants with `ALL`, `NAMES`, `name()`, `Display` and `FromStr` (with
/// [`UnknownName`]): one pattern for every named choice, in this crate and the project's others.
/// [`serde_by_name`](crate::serde_by_name) adds (de)serialisation as the name.
///
/// ```
/// jaggies::named_enum! {
///     /// How hot.
///     pub enum Heat: "heat" {
///         /// Not at all.
///         Mild = "mild",
///         /// Very.
///         Hot = "hot",
///     }
/// }
/// assert_eq!("hot".parse::<Heat>(), Ok(Heat::Hot));
/// assert_eq!(Heat::Mild.to_string(), "mild");
/// assert_eq!("warm".parse::<Heat>().unwrap_err().to_string(), "unknown heat 'warm' (expected one of: mild, hot)");
/// ```
#[macro_export]
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident: $what:literal {
            $($(#[$vmeta:meta])* $variant:ident = $text:literal,)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $($(#[$vmeta])* $variant,)+
        }

        impl $name {
            /// Every value, in the documented order.
            pub const ALL: [$name; [$($text,)+].len()] = [$($name::$variant,)+];
            /// The names, in the same order.
            pub const NAMES: [&'static str; [$($text,)+].len()] = [$($text,)+];

            /// The name, as printed and parsed.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::names::UnknownName;
            fn from_str(s: &str) -> Result<$name, $crate::names::UnknownName> {
                $name::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| $crate::names::UnknownName {
                    what: $what,
                    given: s.to_string(),
                    expected: &$name::NAMES,
                })
            }
        }
    };
}

/// `serde::Serialize` and `Deserialize` for a [`named_enum`](crate::named_enum) type, as its name
/// (the calling crate depends on `serde`).
#[macro_export]
macro_rules! serde_by_name {
    ($name:ident) => {
        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<$name, D::Error> {
                let s = <std::borrow::Cow<'de, str> as serde::Deserialize>::deserialize(deserializer)?;
                s.parse().map_err(serde::de::Error::custom)
            }
        }
    };
}
