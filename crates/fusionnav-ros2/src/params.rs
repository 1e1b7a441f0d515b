//! ROS 2 command-line arguments and parameters: `--ros-args` with `--params-file FILE`,
//! `-p name:=value`, `-r from:=to` and `__node:=name`, as `rclcpp` reads them.
//!
//! A parameters file is the ROS 2 layout: node names at the top (`fusionnav`, `/fusionnav`,
//! or the wildcards `/**` and `**`), each with a `ros__parameters` map; nested maps are dotted
//! names (`dwa: {max_speed: 1.0}` is `dwa.max_speed`, as `ros2 param` shows it). `-p` values
//! are YAML scalars or lists (`-p dwa.max_speed:=1.0`, `-p method:=astar-dwa`), and
//! override the files; later ones win. The navigation node's names, units and defaults are the
//! library's table ([`fusionnav::node`]); `use_sim_time` (bool) is every node's own. A name
//! that no node knows is rejected with its dotted name and where it was set.
//!
//! ```
//! use fusionnav_ros2::params::{RosArgs, nav_config};
//! let args = ["navigate", "--ros-args", "-p", "dwa.max_speed:=1.5", "-p", "use_sim_time:=true"];
//! let (rest, ros) = RosArgs::split(args.iter().map(|s| s.to_string())).unwrap();
//! assert_eq!(rest, ["navigate"]);
//! let (config, use_sim_time) = nav_config(&ros.parameters("fusionnav").unwrap()).unwrap();
//! assert_eq!((config.params.dwa.max_speed, use_sim_time), (1.5, true));
//! let (_, bad) = RosArgs::split(["--ros-args", "-p", "dwa.max_sped:=1"].iter().map(|s| s.to_string())).unwrap();
//! let err = nav_config(&bad.parameters("fusionnav").unwrap()).unwrap_err();
//! assert!(err.to_string().contains("`dwa.max_sped` (set by -p)"), "{err}");
//! ```

use fusionnav::node::{NavParams, NodeConfig, ParamError};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use yaml_rust2::{Yaml, YamlLoader};

/// Why the arguments or parameters are not usable.
#[derive(Debug, thiserror::Error)]
pub enum ArgsError {
    /// A ROS argument without its value, or an unknown one.
    #[error("--ros-args: {0}")]
    Usage(String),
    /// The parameters file cannot be read.
    #[error("cannot read parameters file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The parameters file is not the ROS 2 layout.
    #[error("parameters file {path}: {reason}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the key.
        reason: String,
    },
    /// A `-p` value is not YAML.
    #[error("-p {name}:={value}: {reason}")]
    Value {
        /// The name.
        name: String,
        /// The value.
        value: String,
        /// Why.
        reason: String,
    },
    /// A name no node has.
    #[error("unknown parameter `{name}` (set by {source_}){detail}")]
    Unknown {
        /// The dotted name.
        name: String,
        /// The file or `-p`.
        source_: String,
        /// The reader's words, when a value of a known name has the wrong type.
        detail: String,
    },
    /// A value of the wrong type or out of range.
    #[error("parameter `{name}` (set by {source_}): {reason}")]
    Invalid {
        /// The dotted name.
        name: String,
        /// The file or `-p`.
        source_: String,
        /// Why.
        reason: String,
    },
    /// The parameters together are not usable.
    #[error(transparent)]
    Params(#[from] ParamError),
}

/// One source of parameters, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamSource {
    /// `--params-file FILE`.
    File(PathBuf),
    /// `-p name:=value`.
    Param(String, String),
}

/// The ROS arguments of a command line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RosArgs {
    /// Parameter sources, in order.
    pub sources: Vec<ParamSource>,
    /// Topic remappings `from:=to` (absolute names).
    pub remaps: Vec<(String, String)>,
    /// `__node:=name`.
    pub node_name: Option<String>,
}

/// The parameters a node was given: dotted name -> (value, where it was set).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params(pub BTreeMap<String, (toml::Value, String)>);

impl RosArgs {
    /// Splits a command line into the program's arguments and the ROS arguments (every
    /// `--ros-args` up to `--` or the end).
    pub fn split(args: impl IntoIterator<Item = String>) -> Result<(Vec<String>, Self), ArgsError> {
        let mut rest = Vec::new();
        let mut ros = RosArgs::default();
        let mut it = args.into_iter();
        let mut in_ros = false;
        while let Some(a) = it.next() {
            if !in_ros {
                if a == "--ros-args" {
                    in_ros = true;
                } else {
                    rest.push(a);
                }
                continue;
            }
            let mut value = |flag: &str| {
                it.next()
                    .ok_or_else(|| ArgsError::Usage(format!("{flag} needs a value")))
            };
            match a.as_str() {
                "--" => in_ros = false,
                "--ros-args" => {}
                "-p" | "--param" => {
                    let v = value(&a)?;
                    let (name, val) = v.split_once(":=").ok_or_else(|| {
                        ArgsError::Usage(format!("{a} {v}: expected name:=value"))
                    })?;
                    ros.sources
                        .push(ParamSource::Param(name.to_string(), val.to_string()));
                }
                "--params-file" => ros.sources.push(ParamSource::File(value(&a)?.into())),
                "-r" | "--remap" => {
                    let v = value(&a)?;
                    let (from, to) = v
                        .split_once(":=")
                        .ok_or_else(|| ArgsError::Usage(format!("{a} {v}: expected from:=to")))?;
                    match from {
                        "__node" | "__name" => ros.node_name = Some(to.to_string()),
                        "__ns" => {
                            return Err(ArgsError::Usage(
                                "namespaces (__ns) are not supported".into(),
                            ))
                        }
                        _ => ros.remaps.push((absolute(from), absolute(to))),
                    }
                }
                "--log-level" => {
                    value(&a)?;
                }
                other => {
                    return Err(ArgsError::Usage(format!(
                        "`{other}` is not supported (use -p, --params-file, -r, --log-level)"
                    )))
                }
            }
        }
        Ok((rest, ros))
    }

    /// The name a topic is published or subscribed under, after the remappings.
    pub fn topic(&self, name: &str) -> String {
        let name = absolute(name);
        self.remaps
            .iter()
            .rev()
            .find(|(from, _)| *from == name)
            .map_or(name, |(_, to)| to.clone())
    }

    /// The node's name: `__node:=` when given, else `default`.
    pub fn node<'a>(&'a self, default: &'a str) -> &'a str {
        self.node_name.as_deref().unwrap_or(default)
    }

    /// The parameters for the node `node`: the files' sections for it (or a wildcard), then
    /// the `-p` ones, later sources winning.
    pub fn parameters(&self, node: &str) -> Result<Params, ArgsError> {
        let mut out = Params::default();
        for s in &self.sources {
            match s {
                ParamSource::File(path) => {
                    for (name, v) in read_params_file(path, node)? {
                        out.0.insert(name, (v, path.display().to_string()));
                    }
                }
                ParamSource::Param(name, value) => {
                    let docs = YamlLoader::load_from_str(value).map_err(|e| ArgsError::Value {
                        name: name.clone(),
                        value: value.clone(),
                        reason: e.to_string(),
                    })?;
                    let y = docs
                        .into_iter()
                        .next()
                        .unwrap_or(Yaml::String(String::new()));
                    let v = yaml_to_toml(&y).map_err(|reason| ArgsError::Value {
                        name: name.clone(),
                        value: value.clone(),
                        reason,
                    })?;
                    out.0.insert(name.clone(), (v, "-p".into()));
                }
            }
        }
        Ok(out)
    }
}

impl Params {
    /// Takes `use_sim_time` out (default false).
    pub fn take_use_sim_time(&mut self) -> Result<bool, ArgsError> {
        match self.0.remove("use_sim_time") {
            None => Ok(false),
            Some((toml::Value::Boolean(b), _)) => Ok(b),
            Some((v, source_)) => Err(ArgsError::Invalid {
                name: "use_sim_time".into(),
                source_,
                reason: format!("must be true or false, not {v}"),
            }),
        }
    }

    /// Takes a string parameter out.
    pub fn take_string(&mut self, name: &str) -> Result<Option<String>, ArgsError> {
        match self.0.remove(name) {
            None => Ok(None),
            Some((toml::Value::String(s), _)) => Ok(Some(s)),
            Some((v, source_)) => Err(ArgsError::Invalid {
                name: name.into(),
                source_,
                reason: format!("must be a string, not {v}"),
            }),
        }
    }

    /// Fails on the first parameter left (a node that takes no other parameters).
    pub fn reject_rest(&self) -> Result<(), ArgsError> {
        match self.0.iter().next() {
            Some((name, (_, source_))) => Err(ArgsError::Unknown {
                name: name.clone(),
                source_: source_.clone(),
                detail: String::new(),
            }),
            None => Ok(()),
        }
    }

    /// The parameters as one TOML table, dotted names nested.
    pub fn to_toml(&self) -> Result<toml::Value, ArgsError> {
        let mut root = toml::Table::new();
        for (name, (v, source_)) in &self.0 {
            insert_dotted(&mut root, name, v.clone()).map_err(|reason| ArgsError::Invalid {
                name: name.clone(),
                source_: source_.clone(),
                reason,
            })?;
        }
        Ok(toml::Value::Table(root))
    }
}

/// The navigation node's settings from its parameters, and `use_sim_time`. Each name is
/// checked on its own first, so that an unknown name or a value of the wrong type is reported
/// with its dotted name and its source.
pub fn nav_config(params: &Params) -> Result<(NodeConfig, bool), ArgsError> {
    let mut params = params.clone();
    let use_sim_time = params.take_use_sim_time()?;
    for (name, (v, source_)) in &params.0 {
        let mut one = toml::Table::new();
        insert_dotted(&mut one, name, v.clone()).map_err(|reason| ArgsError::Invalid {
            name: name.clone(),
            source_: source_.clone(),
            reason,
        })?;
        if let Err(e) = toml::Value::Table(one).try_into::<NavParams>() {
            let msg = e.message().to_string();
            return Err(if msg.contains("unknown field") {
                ArgsError::Unknown {
                    name: name.clone(),
                    source_: source_.clone(),
                    detail: String::new(),
                }
            } else {
                ArgsError::Invalid {
                    name: name.clone(),
                    source_: source_.clone(),
                    reason: msg,
                }
            });
        }
    }
    Ok((NodeConfig::from_value(params.to_toml()?)?, use_sim_time))
}

/// `name` made absolute (`cmd_vel` -> `/cmd_vel`).
fn absolute(name: &str) -> String {
    if name.starts_with('/') {
        name.to_string()
    } else {
        format!("/{name}")
    }
}

fn insert_dotted(root: &mut toml::Table, name: &str, v: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = name.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("empty name part".into());
    }
    let mut t = root;
    for p in &parts[..parts.len() - 1] {
        let slot = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match slot {
            toml::Value::Table(sub) => sub,
            _ => return Err(format!("`{p}` is a value and a namespace")),
        };
    }
    t.insert(parts[parts.len() - 1].to_string(), v);
    Ok(())
}

/// A YAML value as TOML (scalars and lists of scalars, as ROS 2 parameters are).
fn yaml_to_toml(y: &Yaml) -> Result<toml::Value, String> {
    Ok(match y {
        Yaml::Integer(i) => toml::Value::Integer(*i),
        Yaml::Real(r) => toml::Value::Float(
            r.parse::<f64>()
                .map_err(|_| format!("`{r}` is not a number"))?,
        ),
        Yaml::Boolean(b) => toml::Value::Boolean(*b),
        Yaml::String(s) => toml::Value::String(s.clone()),
        Yaml::Array(a) => toml::Value::Array(a.iter().map(yaml_to_toml).collect::<Result<_, _>>()?),
        Yaml::Null => return Err("a parameter cannot be null".into()),
        Yaml::Hash(_) => return Err("a value cannot be a map here".into()),
        _ => return Err("not a parameter value".into()),
    })
}

/// The parameters of `node` in a ROS 2 parameters file, dotted names flattened.
pub fn read_params_file(path: &Path, node: &str) -> Result<Vec<(String, toml::Value)>, ArgsError> {
    let text = std::fs::read_to_string(path).map_err(|source| ArgsError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let fail = |reason: String| ArgsError::File {
        path: path.to_path_buf(),
        reason,
    };
    let docs = YamlLoader::load_from_str(&text).map_err(|e| fail(e.to_string()))?;
    let mut out = Vec::new();
    let Some(doc) = docs.first() else {
        return Ok(out);
    };
    let Yaml::Hash(top) = doc else {
        return Err(fail(
            "the top level must map node names to `ros__parameters`".into(),
        ));
    };
    let plain = node.trim_start_matches('/');
    for (k, v) in top {
        let Yaml::String(key) = k else {
            return Err(fail(format!("node name {k:?} is not a string")));
        };
        let matches = matches!(key.as_str(), "/**" | "**") || key.trim_start_matches('/') == plain;
        let Yaml::Hash(section) = v else {
            return Err(fail(format!(
                "`{key}` must be a map with `ros__parameters`"
            )));
        };
        for (sk, sv) in section {
            if sk.as_str() != Some("ros__parameters") {
                return Err(fail(format!(
                    "`{key}.{}`: only `ros__parameters` is allowed under a node name",
                    sk.as_str().unwrap_or("?")
                )));
            }
            if !matches {
                continue;
            }
            flatten(sv, "", &mut out).map_err(|(name, reason)| {
                fail(format!("`{key}.ros__parameters.{name}`: {reason}"))
            })?;
        }
    }
    Ok(out)
}

fn flatten(
    y: &Yaml,
    prefix: &str,
    out: &mut Vec<(String, toml::Value)>,
) -> Result<(), (String, String)> {
    match y {
        Yaml::Hash(h) => {
            for (k, v) in h {
                let Some(k) = k.as_str() else {
                    return Err((prefix.to_string(), format!("key {k:?} is not a string")));
                };
                let name = if prefix.is_empty() {
                    k.to_string()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(v, &name, out)?;
            }
            Ok(())
        }
        other => {
            let v = yaml_to_toml(other).map_err(|r| (prefix.to_string(), r))?;
            out.push((prefix.to_string(), v));
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ros(args: &[&str]) -> RosArgs {
        RosArgs::split(args.iter().map(|s| s.to_string()))
            .unwrap()
            .1
    }

    fn temp_file(name: &str, text: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("fusionnav-ros2-params-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn a_params_file_nests_and_p_overrides() {
        let f = temp_file(
            "nav.yaml",
            "fusionnav:\n  ros__parameters:\n    use_sim_time: true\n    method: astar-dwa\n    obstacle_inset: 0.5\n    robot:\n      radius: 0.1\n    dwa:\n      max_speed: 2\n      weights: {heading: 0.2}\n    improved.detour_guard: false\nother_node:\n  ros__parameters:\n    whatever: 1\n",
        );
        let r = ros(&[
            "--ros-args",
            "--params-file",
            f.to_str().unwrap(),
            "-p",
            "dwa.max_speed:=1.25",
            "-p",
            "robot.radius:=0.2",
        ]);
        let p = r.parameters("fusionnav").unwrap();
        assert_eq!(p.0["dwa.max_speed"].1, "-p");
        assert_eq!(p.0["obstacle_inset"].1, f.display().to_string());
        let (c, sim) = nav_config(&p).unwrap();
        assert!(sim);
        assert_eq!(c.params.method, "astar-dwa");
        assert_eq!(c.params.dwa.max_speed, 1.25);
        assert_eq!(c.params.robot.radius, 0.2);
        assert_eq!(c.params.obstacle_inset, 0.5);
        assert_eq!(c.params.dwa.weights.heading, 0.2);
        assert!(!c.params.improved.detour_guard);
        assert!(c.given.contains("dwa.max_speed"), "{:?}", c.given);
        // A wildcard section applies to every node; another node's section does not.
        let w = temp_file(
            "w.yaml",
            "/**:\n  ros__parameters:\n    goal_tolerance: 0.25\n",
        );
        let (c, sim) = nav_config(
            &ros(&["--ros-args", "--params-file", w.to_str().unwrap()])
                .parameters("fusionnav")
                .unwrap(),
        )
        .unwrap();
        assert_eq!((c.params.goal_tolerance, sim), (0.25, false));
        let p = ros(&["--ros-args", "--params-file", f.to_str().unwrap()])
            .parameters("other_node")
            .unwrap();
        assert_eq!(p.0.len(), 1);
    }

    #[test]
    fn unknown_names_and_bad_values_are_named_with_their_source() {
        let f = temp_file(
            "bad.yaml",
            "fusionnav:\n  ros__parameters:\n    robot:\n      radios: 0.1\n",
        );
        let r = ros(&["--ros-args", "--params-file", f.to_str().unwrap()]);
        let e = nav_config(&r.parameters("fusionnav").unwrap())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown parameter `robot.radios`") && e.contains("bad.yaml"),
            "{e}"
        );
        let e = nav_config(
            &ros(&["--ros-args", "-p", "dwa.max_speed:=fast"])
                .parameters("fusionnav")
                .unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("`dwa.max_speed` (set by -p)"), "{e}");
        let e = nav_config(
            &ros(&["--ros-args", "-p", "use_sim_time:=3"])
                .parameters("fusionnav")
                .unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("use_sim_time"), "{e}");
        let e = nav_config(
            &ros(&["--ros-args", "-p", "navigator.d_th:=-1.0"])
                .parameters("fusionnav")
                .unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("navigator.d_th"), "{e}");
        let e = nav_config(
            &ros(&["--ros-args", "-p", "method:=dwa"])
                .parameters("fusionnav")
                .unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("method"), "{e}");
        // Files that are not the ROS 2 layout name the key.
        let f = temp_file("flat.yaml", "fusionnav:\n  max_speed: 1\n");
        let e = ros(&["--ros-args", "--params-file", f.to_str().unwrap()])
            .parameters("fusionnav")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("flat.yaml") && e.contains("fusionnav.max_speed"),
            "{e}"
        );
        let e = ros(&["--ros-args", "--params-file", "/nonexistent/p.yaml"])
            .parameters("fusionnav")
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/p.yaml"), "{e}");
        let f = temp_file(
            "null.yaml",
            "fusionnav:\n  ros__parameters:\n    dwa:\n      max_speed:\n",
        );
        let e = ros(&["--ros-args", "--params-file", f.to_str().unwrap()])
            .parameters("fusionnav")
            .unwrap_err()
            .to_string();
        assert!(e.contains("dwa.max_speed") && e.contains("null"), "{e}");
    }

    #[test]
    fn arguments_split_and_remap() {
        let (rest, r) = RosArgs::split(
            [
                "sim-robot",
                "s.toml",
                "--ros-args",
                "-r",
                "cmd_vel:=/robot/cmd_vel",
                "-r",
                "__node:=sim",
                "--log-level",
                "info",
                "--",
                "--rate",
                "20",
            ]
            .iter()
            .map(|s| s.to_string()),
        )
        .unwrap();
        assert_eq!(rest, ["sim-robot", "s.toml", "--rate", "20"]);
        assert_eq!(r.topic("/cmd_vel"), "/robot/cmd_vel");
        assert_eq!(r.topic("odom"), "/odom");
        assert_eq!(r.node("fusionnav_sim"), "sim");
        for bad in [
            &["--ros-args", "-p"][..],
            &["--ros-args", "-p", "x"],
            &["--ros-args", "--enclave", "e"],
        ] {
            assert!(
                RosArgs::split(bad.iter().map(|s| s.to_string())).is_err(),
                "{bad:?}"
            );
        }
        let mut p = ros(&["--ros-args", "-p", "frame_id:=world", "-p", "x:=1"])
            .parameters("map_server")
            .unwrap();
        assert_eq!(p.take_string("frame_id").unwrap().as_deref(), Some("world"));
        assert!(p.reject_rest().unwrap_err().to_string().contains("`x`"));
    }
}
