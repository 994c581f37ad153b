//! Prints the sampled centre line of one lane of an OpenDRIVE file as CSV
//! (`s,x,y,psi,kappa,s_road`), for plotting and checks:
//! `cargo run -p opendrive --example xodr_samples -- FILE [ROAD_ID [LANE_ID [MAX_SPACING]]]`
//! (road id `-` for the default road, lane id `0` for the reference line).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(file) = args.first() else {
        eprintln!("usage: xodr_samples FILE [ROAD_ID|- [LANE_ID [MAX_SPACING]]]");
        return ExitCode::from(2);
    };
    let road = args.get(1).map(String::as_str).filter(|r| *r != "-");
    let lane = match args.get(2).map(|l| l.parse::<i32>()) {
        None => None,
        Some(Ok(l)) => Some(l),
        Some(Err(e)) => {
            eprintln!("lane id: {e}");
            return ExitCode::from(2);
        }
    };
    let spacing = match args.get(3).map(|s| s.parse::<f64>()) {
        None => 0.25,
        Some(Ok(s)) => s,
        Some(Err(e)) => {
            eprintln!("spacing: {e}");
            return ExitCode::from(2);
        }
    };
    let result = opendrive::read_file(std::path::Path::new(file), &opendrive::Limits::default())
        .and_then(|text| match lane {
            Some(0) => opendrive::reference_line(&text, road, spacing),
            _ => opendrive::lane_centre_line(&text, road, lane, spacing),
        });
    match result {
        Ok(line) => {
            eprintln!(
                "road '{}', lane {}, {} samples, {:.3} m{}",
                line.road_id,
                line.lane_id,
                line.samples.len(),
                line.length(),
                if line.reversed { ", reversed" } else { "" }
            );
            println!("s,x,y,psi,kappa,s_road");
            for p in &line.samples {
                println!("{},{},{},{},{},{}", p.s, p.x, p.y, p.psi, p.kappa, p.s_road);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
