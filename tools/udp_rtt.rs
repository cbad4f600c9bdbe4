//! The physical floor of a lockstep period: a UDP round trip between two processes over
//! 127.0.0.1, blocking receives on both sides (no spinning), as `benches/ros2_nodes.sh` measures
//! it beside the nodes (benches/README.md, "ROS 2 nodes").
//!
//!     rustc -O tools/udp_rtt.rs -o /tmp/udp_rtt
//!     /tmp/udp_rtt echo 127.0.0.1:47000 &          # the echo process
//!     /tmp/udp_rtt ping 127.0.0.1:47000 5001 200   # round trips, payload bytes
//!
//! `ping` prints `udp rtt: median M µs (10–90 %: A–B µs) over N round trips`; the first 100
//! round trips are a warm-up and not counted. Standard library only.

use std::net::UdpSocket;
use std::time::{Duration, Instant};

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let usage = || {
        eprintln!("usage: udp_rtt echo ADDR | udp_rtt ping ADDR ROUND_TRIPS PAYLOAD_BYTES");
        std::process::exit(2)
    };
    let (Some(mode), Some(addr)) = (args.get(1), args.get(2)) else {
        usage()
    };
    match mode.as_str() {
        "echo" => {
            let s = UdpSocket::bind(addr)?;
            let mut buf = [0u8; 65536];
            loop {
                let (n, from) = s.recv_from(&mut buf)?;
                if n == 0 {
                    return Ok(()); // an empty datagram ends the echo
                }
                s.send_to(&buf[..n], from)?;
            }
        }
        "ping" => {
            let parse = |i: usize| -> usize {
                match args.get(i).map(|a| a.parse::<usize>()) {
                    Some(Ok(v)) => v,
                    _ => usage(),
                }
            };
            let (trips, bytes) = (parse(3).max(1), parse(4).clamp(1, 65000));
            let s = UdpSocket::bind("127.0.0.1:0")?;
            s.connect(addr)?;
            s.set_read_timeout(Some(Duration::from_secs(2)))?;
            let out = vec![7u8; bytes];
            let mut buf = vec![0u8; 65536];
            let mut rtt = Vec::with_capacity(trips);
            for i in 0..trips + 100 {
                let t0 = Instant::now();
                s.send(&out)?;
                s.recv(&mut buf)?;
                if i >= 100 {
                    rtt.push(t0.elapsed().as_secs_f64() * 1e6);
                }
            }
            s.send(&[])?;
            rtt.sort_by(f64::total_cmp);
            let at = |q: f64| rtt[(q * (rtt.len() as f64 - 1.0)).round() as usize];
            println!(
                "udp rtt: median {:.1} µs (10–90 %: {:.1}–{:.1} µs) over {} round trips",
                at(0.5),
                at(0.1),
                at(0.9),
                rtt.len()
            );
            Ok(())
        }
        _ => usage(),
    }
}
