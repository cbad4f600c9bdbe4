//! The script: the frames as data, and the behaviour that shows them.

use std::fmt::Write as _;

use super::frames::Frames;
use super::view::mm;
use super::zoom::{INSET_PX, MIN_HALF_MM};

/// The `<script>` of the animation whose root element has id `id`: the data `D`, the root,
/// and [`SCRIPT`].
pub(super) fn script(id: &str, frames: &Frames) -> String {
    let mut h = String::new();
    // data: reference then runs, interleaved per frame
    let _ = write!(
        h,
        "<script>(function(){{var D={{n:{n},dt:{dt},t0:{t0},r:[",
        n = frames.count,
        dt = frames.dt,
        t0 = frames.t0
    );
    for (k, [x, y]) in frames.reference.iter().enumerate() {
        let _ = write!(h, "{}{},{}", if k == 0 { "" } else { "," }, mm(*x), mm(*y));
    }
    h.push_str("],p:[");
    for (i, f) in frames.runs.iter().enumerate() {
        h.push_str(if i == 0 { "[" } else { ",[" });
        h.push_str(&run_data(f));
        h.push(']');
    }
    let _ = write!(
        h,
        "]}};\nvar root=document.getElementById(\"{id}\"),ZMIN={MIN_HALF_MM},ZPX={INSET_PX};"
    );
    h.push_str(SCRIPT);
    h.push_str("})();</script>\n");
    h
}

/// One run's frames as `x,y,φ` in mm and milliradians, the heading wrapped into (−π, π].
fn run_data(f: &[[f64; 3]]) -> String {
    let mut h = String::new();
    for (k, [x, y, phi]) in f.iter().enumerate() {
        // heading wrapped into (−π, π], milliradians
        let w = phi.sin().atan2(phi.cos());
        let _ = write!(
            h,
            "{}{},{},{}",
            if k == 0 { "" } else { "," },
            mm(*x),
            mm(*y),
            (w * 1000.0).round() as i64
        );
    }
    h
}

/// The animation's behaviour; `D` (data) and `root` are defined before it.
///
/// Playback follows the clock: at speed `s` the frame shown is the one of the simulated time
/// `s` × the time since play was pressed (frames are skipped when the page draws slower). It
/// plays once on load, unless the reader asked for reduced motion (`prefers-reduced-motion`);
/// `?autoplay` in the address plays it in any case. The magnified view is centred on the
/// robots' centroid; its half-width is the next 1-2-5 step above 1.5 × the robots' largest
/// offset from it (at least `ZMIN` mm), and its bar the largest 1-2-5 length up to 0.8 × the
/// half-width.
const SCRIPT: &str = "\
var trails=root.querySelectorAll('.trail'),robots=root.querySelectorAll('.robot'),\
refpt=root.querySelector('.refpt'),play=root.querySelector('.play'),\
slider=root.querySelector('.slider'),speed=root.querySelector('.speed'),\
time=root.querySelector('.time'),zoom=root.querySelector('.zoom'),\
ztrails=root.querySelectorAll('.ztrail'),zdots=root.querySelectorAll('.zdot'),\
zrefpt=root.querySelector('.zrefpt'),zbar=root.querySelector('.zbar'),\
zbartext=root.querySelector('.zbartext'),zbarbg=root.querySelector('.zbarbg'),k=0,timer=null,pts=[],rpts=[];\
for(var i=0;i<D.p.length;i++){var a=D.p[i],s=[];\
for(var j=0;j<D.n;j++){s.push(a[3*j]+','+a[3*j+1]);}pts.push(s);}\
for(var j=0;j<D.n;j++){rpts.push(D.r[2*j]+','+D.r[2*j+1]);}\
root.querySelector('.zref').setAttribute('points',rpts.join(' '));\
function step(v,up){var m=Math.pow(10,Math.floor(Math.log(v)/Math.LN10)),f=v/m;\
return (up?(f<=1?1:f<=2?2:f<=5?5:10):(f>=5?5:f>=2?2:1))*m;}\
function magnify(k){var n=D.p.length,cx=0,cy=0,d=0,i,a;if(n===0){return;}\
for(i=0;i<n;i++){a=D.p[i];cx+=a[3*k]/n;cy+=a[3*k+1]/n;}\
for(i=0;i<n;i++){a=D.p[i];d=Math.max(d,Math.abs(a[3*k]-cx),Math.abs(a[3*k+1]-cy));}\
var h=step(Math.max(ZMIN,1.5*d),true),b=step(0.8*h,false);\
zoom.setAttribute('viewBox',(cx-h)+' '+(-cy-h)+' '+2*h+' '+2*h);\
for(i=0;i<n;i++){a=D.p[i];zdots[i].setAttribute('cx',a[3*k]);\
zdots[i].setAttribute('cy',a[3*k+1]);zdots[i].setAttribute('r',h/30);\
ztrails[i].setAttribute('points',pts[i].slice(0,k+1).join(' '));}\
zrefpt.setAttribute('cx',D.r[2*k]);zrefpt.setAttribute('cy',D.r[2*k+1]);\
zrefpt.setAttribute('r',h/15);\
var u=2*h/ZPX,x0=cx-h+10*u,y0=-cy+h-10*u;\
zbar.setAttribute('x1',x0);zbar.setAttribute('x2',x0+b);\
zbar.setAttribute('y1',y0);zbar.setAttribute('y2',y0);\
zbarbg.setAttribute('x',x0-6*u);zbarbg.setAttribute('y',y0-20*u);\
zbarbg.setAttribute('width',b+60*u);zbarbg.setAttribute('height',26*u);\
zbartext.setAttribute('x',x0);zbartext.setAttribute('y',y0-6*u);\
zbartext.setAttribute('font-size',12*u);\
zbartext.textContent=b>=1000?(b/1000)+' m':b+' mm';}\
function show(f){k=Math.max(0,Math.min(D.n-1,f));\
for(var i=0;i<D.p.length;i++){var a=D.p[i];\
robots[i].setAttribute('transform','translate('+a[3*k]+','+a[3*k+1]+') rotate('+\
(a[3*k+2]*0.18/Math.PI).toFixed(2)+')');\
trails[i].setAttribute('points',pts[i].slice(0,k+1).join(' '));}\
refpt.setAttribute('cx',D.r[2*k]);refpt.setAttribute('cy',D.r[2*k+1]);magnify(k);\
slider.value=k;time.textContent='t = '+(D.t0+k*D.dt).toFixed(2)+' s';\
root.setAttribute('data-frame',k);}\
function stop(){if(timer!==null){clearInterval(timer);timer=null;}play.textContent='play';}\
function start(){stop();if(k>=D.n-1){show(0);}play.textContent='pause';\
var f0=k,t0=Date.now(),s=parseFloat(speed.value);\
timer=setInterval(function(){\
var f=f0+Math.floor((Date.now()-t0)*s/(1000*D.dt));\
if(f>=D.n-1){show(D.n-1);stop();}else if(f!==k){show(f);}},30);}\
play.addEventListener('click',function(){if(timer===null){start();}else{stop();}});\
slider.addEventListener('input',function(){stop();show(parseInt(slider.value,10));});\
speed.addEventListener('change',function(){if(timer!==null){start();}});\
var still=!!(window.matchMedia&&window.matchMedia('(prefers-reduced-motion: reduce)').matches);\
show(0);if(/[?&]autoplay\\b/.test(location.search)||!still){start();}";
