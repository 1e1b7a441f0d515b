//! The three ROS 2 nodes of the `fusionnav-ros2` binary, and what they share: the DDS context
//! (domain `ROS_DOMAIN_ID`, loopback-only discovery when `ROS_AUTOMATIC_DISCOVERY_RANGE` is
//! `LOCALHOST` or `ROS_LOCALHOST_ONLY=1`), typed publishers and subscriptions on the topics of
//! [`crate::qos`], and the node's clock (`use_sim_time`). A node runs until it is ended: SIGINT
//! or SIGTERM end the map server and the simulated robot at once, and the navigator after its
//! current cycle (a zero twist sent, its recording finished); peers drop a node when its DDS
//! lease runs out.
//!
//! Each node is a plain loop at its own rate that takes what arrived from its subscriptions
//! (`take`, never blocking) and publishes; RustDDS runs discovery and the wire on its own
//! threads, so no async executor is needed.

pub mod map_server;
pub mod navigate;
pub mod sim_robot;

use crate::msg::builtin_interfaces::Time;
use crate::msg::{rosgraph_msgs, RosMsg};
use crate::params::RosArgs;
use crate::qos::Topic;
use anyhow::{anyhow, Result};
use ros2_client::{
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, Subscription,
};

/// The domain id of `ROS_DOMAIN_ID` (default 0; ROS 2 allows 0..=232).
pub fn domain_id() -> Result<u16> {
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(s) if s.trim().is_empty() => Ok(0),
        Ok(s) => match s.trim().parse::<u16>() {
            Ok(d) if d <= 232 => Ok(d),
            _ => Err(anyhow!("ROS_DOMAIN_ID={s}: must be a number in 0..=232")),
        },
    }
}

/// Whether discovery stays on this machine's loopback (`ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`,
/// or the older `ROS_LOCALHOST_ONLY=1`).
pub fn localhost_only() -> bool {
    std::env::var("ROS_AUTOMATIC_DISCOVERY_RANGE")
        .is_ok_and(|v| v.eq_ignore_ascii_case("localhost"))
        || std::env::var("ROS_LOCALHOST_ONLY").is_ok_and(|v| v.trim() == "1")
}

/// A node with its DDS context and its ROS arguments.
pub struct RosNode {
    /// The node.
    pub node: Node,
    /// The ROS arguments (remappings).
    pub args: RosArgs,
    /// The node's name.
    pub name: String,
    /// Keeps the DDS participant alive.
    _context: Context,
}

impl RosNode {
    /// Starts the node `name` (or `__node:=`) in the domain of `ROS_DOMAIN_ID`.
    pub fn new(default_name: &str, args: RosArgs) -> Result<Self> {
        let domain = domain_id()?;
        let mut builder = ros2_client::dds::rustdds::DomainParticipantBuilder::new(domain);
        if localhost_only() {
            builder = builder.with_only_networks([std::net::IpAddr::from([127, 0, 0, 1])]);
        }
        let participant = builder
            .build()
            .map_err(|e| anyhow!("cannot join DDS domain {domain}: {e:?}"))?;
        let context = Context::from_domain_participant(participant)
            .map_err(|e| anyhow!("cannot make a ROS 2 context: {e:?}"))?;
        let name = args.node(default_name).to_string();
        let node_name =
            NodeName::new("/", &name).map_err(|e| anyhow!("node name `{name}`: {e:?}"))?;
        let node = context
            .new_node(
                node_name,
                NodeOptions::new()
                    .enable_rosout(false)
                    .start_parameter_services(false),
            )
            .map_err(|e| anyhow!("cannot start node `{name}`: {e:?}"))?;
        eprintln!(
            "[{name}] ROS 2 domain {domain}{}",
            if localhost_only() {
                ", localhost only"
            } else {
                ""
            }
        );
        Ok(Self {
            node,
            args,
            name,
            _context: context,
        })
    }

    fn topic<M: RosMsg>(&mut self, topic: Topic) -> Result<ros2_client::dds::rustdds::Topic> {
        let name = self.args.topic(topic.name());
        let parsed = Name::parse(&name).map_err(|e| anyhow!("topic name `{name}`: {e:?}"))?;
        self.node
            .create_topic(
                &parsed,
                MessageTypeName::new(M::PACKAGE, M::NAME),
                &topic.qos().profile(),
            )
            .map_err(|e| anyhow!("cannot create topic {name}: {e:?}"))
    }

    /// A publisher of `M` on `topic`, with the topic's QoS.
    pub fn publisher<M: RosMsg>(&mut self, topic: Topic) -> Result<Publisher<M>> {
        let t = self.topic::<M>(topic)?;
        self.node
            .create_publisher(&t, Some(topic.qos().profile()))
            .map_err(|e| anyhow!("cannot publish {}: {e:?}", topic.name()))
    }

    /// A subscription to `M` on `topic`, with the topic's QoS.
    pub fn subscription<M: RosMsg + 'static>(&mut self, topic: Topic) -> Result<Subscription<M>> {
        let t = self.topic::<M>(topic)?;
        self.node
            .create_subscription(&t, Some(topic.qos().profile()))
            .map_err(|e| anyhow!("cannot subscribe to {}: {e:?}", topic.name()))
    }
}

/// Publishes, logging a failure once per topic instead of failing the node.
pub fn send<M: RosMsg + std::fmt::Debug>(p: &Publisher<M>, msg: M, what: &str, failed: &mut bool) {
    match p.publish(msg) {
        Ok(()) => *failed = false,
        Err(e) => {
            if !*failed {
                eprintln!("warning: cannot publish {what}: {e:?}");
            }
            *failed = true;
        }
    }
}

/// The newest message waiting on a subscription (older ones are dropped), if any.
pub fn take_latest<M: RosMsg + 'static>(s: &Subscription<M>) -> Option<M> {
    let mut last = None;
    // Bounded: a subscription holds at most its history depth.
    for _ in 0..10_000 {
        match s.take() {
            Ok(Some((m, _))) => last = Some(m),
            Ok(None) => break,
            Err(e) => {
                eprintln!("warning: dropped a message that did not decode: {e:?}");
            }
        }
    }
    last
}

/// Every message waiting on a subscription, oldest first.
pub fn take_all<M: RosMsg + 'static>(s: &Subscription<M>) -> Vec<M> {
    let mut out = Vec::new();
    for _ in 0..10_000 {
        match s.take() {
            Ok(Some((m, _))) => out.push(m),
            Ok(None) => break,
            Err(e) => eprintln!("warning: dropped a message that did not decode: {e:?}"),
        }
    }
    out
}

/// A node's clock: the wall clock, or the latest `/clock` when `use_sim_time` is set.
pub struct Clock {
    sim: Option<(Subscription<rosgraph_msgs::Clock>, Time)>,
}

impl Clock {
    /// The clock of `node`; with `use_sim_time`, subscribes `/clock`.
    pub fn new(node: &mut RosNode, use_sim_time: bool) -> Result<Self> {
        let sim = if use_sim_time {
            Some((node.subscription(Topic::Clock)?, Time::default()))
        } else {
            None
        };
        Ok(Self { sim })
    }

    /// Whether the clock is `/clock`.
    pub fn simulated(&self) -> bool {
        self.sim.is_some()
    }

    /// Now: the wall clock (since the Unix epoch) or the latest `/clock` (zero before the first).
    pub fn now(&mut self) -> Time {
        match &mut self.sim {
            Some((sub, t)) => {
                if let Some(c) = take_latest(sub) {
                    *t = c.clock;
                }
                *t
            }
            None => wall_time(),
        }
    }
}

/// The wall clock as a ROS time.
pub fn wall_time() -> Time {
    let d = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    Time::from_nanos(d.as_nanos().min(i64::MAX as u128) as i64)
}

/// Sleeps until `next`, then moves it one `period` on (skipping periods that were missed, so a
/// slow cycle does not make a burst).
pub fn sleep_until(next: &mut std::time::Instant, period: std::time::Duration) {
    let now = std::time::Instant::now();
    if *next > now {
        std::thread::sleep(*next - now);
    }
    *next += period;
    let now = std::time::Instant::now();
    if *next + period < now {
        *next = now + period;
    }
}
