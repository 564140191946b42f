//! Error messages in the master's words: a model crate names its parameters by its own
//! configuration paths (`joint.stiffness[2]`, 0-based), a master knows only the
//! modelDescription names (`K[3]`, 1-based). [`rename`] rewrites a message with a table of
//! `(internal path, FMI name template)`; in a template `{i}` is the 1-based index and `{axis}`
//! the index as `x`, `y`, `z`.

/// Rewrite every occurrence of a table entry's internal path (optionally followed by `[k]`)
/// in `message`. Longer paths win over their prefixes; text that matches nothing is kept.
pub fn rename(message: &str, table: &[(&str, &str)]) -> String {
    let mut order: Vec<&(&str, &str)> = table.iter().collect();
    order.sort_by_key(|(from, _)| std::cmp::Reverse(from.len()));
    let bytes = message.as_bytes();
    let mut out = String::with_capacity(message.len());
    let mut pos = 0;
    'scan: while pos < message.len() {
        let at_boundary = pos == 0 || !is_ident(bytes[pos - 1]);
        if at_boundary {
            for (from, to) in &order {
                if !message[pos..].starts_with(from) {
                    continue;
                }
                let mut end = pos + from.len();
                let mut index = None;
                if message[end..].starts_with('[')
                    && let Some(close) = message[end..].find(']')
                    && let Ok(k) = message[end + 1..end + close].parse::<usize>()
                {
                    index = Some(k);
                    end += close + 1;
                }
                if end < message.len() && is_ident(bytes[end]) && index.is_none() {
                    continue; // a longer identifier that merely starts with `from`
                }
                let rendered = match index {
                    Some(k) => to
                        .replace("{i}", &(k + 1).to_string())
                        .replace("{axis}", ["x", "y", "z"].get(k).copied().unwrap_or("?")),
                    None => to
                        .replace("[{i}]", "[i]")
                        .replace("{i}", "i")
                        .replace(".{axis}", ".x|y|z"),
                };
                out.push_str(&rendered);
                pos = end;
                continue 'scan;
            }
        }
        let c = message[pos..].chars().next().unwrap_or(' ');
        out.push(c);
        pos += c.len_utf8();
    }
    out
}

fn is_ident(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b == b'.'
}

#[cfg(test)]
mod tests {
    use super::rename;

    const T: &[(&str, &str)] = &[
        ("joint.stiffness", "K[{i}]"),
        ("joint.damping.zeta", "damping_ratio"),
        ("accelerometer.noise_density", "acc.noise_density.{axis}"),
        ("sensor_poses.alpha", "acc_pose[{i}].alpha"),
    ];

    #[test]
    fn indices_become_one_based_names() {
        assert_eq!(
            rename(
                "invalid plant parameter `joint.stiffness[2]` = -5: must be > 0",
                T
            ),
            "invalid plant parameter `K[3]` = -5: must be > 0"
        );
        assert_eq!(rename("joint.damping.zeta = -1", T), "damping_ratio = -1");
        assert_eq!(
            rename("accelerometer.noise_density[2] < 0", T),
            "acc.noise_density.z < 0"
        );
        assert_eq!(
            rename("sensor_poses.alpha[6] is not finite", T),
            "acc_pose[7].alpha is not finite"
        );
        assert_eq!(
            rename("nothing here: joint.stiffnesses", T),
            "nothing here: joint.stiffnesses"
        );
        assert_eq!(rename("all of joint.stiffness", T), "all of K[i]");
        assert_eq!(rename("ünïcode stays", T), "ünïcode stays");
    }
}
