set terminal pngcairo size 2400,1680 font ',11'
set output 'rd.png'
set multiplot layout 3,4
set logscale y
set grid
set xlabel 'bits per vertex'
set ylabel 'Hausdorff (% of diagonal)'
set xrange [0:17]
set key top right font ',9'
set title 'alligator (3208 vertices)'
plot 'data/alligator_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/alligator_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/alligator_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/alligator_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/alligator_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'beetle (1148 vertices)'
plot 'data/beetle_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/beetle_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/beetle_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/beetle_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/beetle_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'cheburashka (6669 vertices)'
plot 'data/cheburashka_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/cheburashka_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/cheburashka_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/cheburashka_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/cheburashka_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'fandisk (6475 vertices)'
plot 'data/fandisk_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/fandisk_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/fandisk_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/fandisk_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/fandisk_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'homer (6002 vertices)'
plot 'data/homer_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/homer_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/homer_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/homer_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/homer_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'rocker-arm (10044 vertices)'
plot 'data/rocker-arm_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/rocker-arm_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/rocker-arm_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/rocker-arm_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/rocker-arm_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'spot (2930 vertices)'
plot 'data/spot_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/spot_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/spot_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/spot_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/spot_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'stanford-bunny (34834 vertices)'
plot 'data/stanford-bunny_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/stanford-bunny_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/stanford-bunny_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/stanford-bunny_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/stanford-bunny_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'suzanne (505 vertices)'
plot 'data/suzanne_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/suzanne_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/suzanne_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/suzanne_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/suzanne_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'teapot (3241 vertices)'
plot 'data/teapot_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/teapot_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/teapot_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/teapot_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/teapot_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
set title 'woody (694 vertices)'
plot 'data/woody_paper.dat' using 1:2 with linespoints lw 2 pt 4 title "B-spline, paper's setting", 'data/woody_splinemesh.dat' using 1:2 with linespoints lw 2 pt 5 title "splinemesh (auto)", 'data/woody_spectral.dat' using 1:2 with linespoints lw 2 pt 6 title "spectral (Karni-Gotsman)", 'data/woody_tg.dat' using 1:2 with linespoints lw 2 pt 7 title "TG (mode tg)", 'data/woody_draco.dat' using 1:2 with linespoints lw 2 pt 8 title "Draco -cl 10 (for MPEG-4)"
unset multiplot
