<!-- stream time 2.0 s: held 84.34 -> 85.65 MB, in use 82.62 -> 83.54 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1782" count="54"/>
  <size from="49" to="49" total="980" count="20"/>
  <size from="65" to="65" total="2860" count="44"/>
  <size from="81" to="81" total="1620" count="20"/>
  <size from="97" to="97" total="2134" count="22"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="209" to="209" total="418" count="2"/>
  <size from="337" to="337" total="674" count="2"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="657" to="657" total="657" count="1"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="881" to="881" total="1762" count="2"/>
  <size from="1041" to="1073" total="2114" count="2"/>
  <size from="1537" to="1537" total="1537" count="1"/>
  <size from="45217" to="55297" total="100514" count="2"/>
  <size from="636145" to="636145" total="636145" count="1"/>
  <unsorted from="39441" to="39441" total="39441" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="183" size="928822"/>
<system type="current" size="64380928"/>
<system type="max" size="64380928"/>
<aspace type="total" size="64380928"/>
<aspace type="mprotect" size="64380928"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="245" count="5"/>
  <size from="113" to="113" total="339" count="3"/>
  <size from="11553" to="11553" total="11553" count="1"/>
  <size from="66017" to="66017" total="66017" count="1"/>
  <size from="98305" to="98305" total="98305" count="1"/>
  <size from="458817" to="458817" total="458817" count="1"/>
  <unsorted from="1345" to="1345" total="1345" count="1"/>
</sizes>
<total type="fast" count="2" size="112"/>
<total type="rest" count="15" size="640046"/>
<system type="current" size="16855040"/>
<system type="max" size="16855040"/>
<aspace type="total" size="16855040"/>
<aspace type="mprotect" size="16855040"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="17" to="32" total="96" count="3"/>
  <size from="33" to="48" total="192" count="4"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="273" to="273" total="546" count="2"/>
  <size from="4161" to="4161" total="4161" count="1"/>
  <size from="19937" to="19937" total="19937" count="1"/>
  <size from="108561" to="131057" total="239618" count="2"/>
  <size from="295425" to="295425" total="295425" count="1"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="8" size="352"/>
<total type="rest" count="11" size="561914"/>
<system type="current" size="8437760"/>
<system type="max" size="8437760"/>
<aspace type="total" size="8437760"/>
<aspace type="mprotect" size="8437760"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="192" count="4"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="112" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="1281" to="1281" total="1281" count="1"/>
  <unsorted from="513" to="513" total="513" count="1"/>
</sizes>
<total type="fast" count="7" size="432"/>
<total type="rest" count="7" size="78950"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="17" size="896"/>
<total type="rest" count="216" size="2209732"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="89808896"/>
<system type="max" size="89808896"/>
<aspace type="total" size="89808896"/>
<aspace type="mprotect" size="89808896"/>
</malloc>
<!-- stream time 5.0 s: held 85.65 -> 89.31 MB, in use 83.57 -> 85.42 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1584" count="48"/>
  <size from="49" to="49" total="931" count="19"/>
  <size from="65" to="65" total="3055" count="47"/>
  <size from="81" to="81" total="1539" count="19"/>
  <size from="97" to="97" total="2037" count="21"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="209" to="209" total="418" count="2"/>
  <size from="337" to="337" total="674" count="2"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="433" to="433" total="866" count="2"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="657" to="657" total="657" count="1"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="881" to="881" total="2643" count="3"/>
  <size from="1073" to="1073" total="1073" count="1"/>
  <size from="1169" to="1169" total="1169" count="1"/>
  <size from="2129" to="2129" total="2129" count="1"/>
  <size from="44065" to="55297" total="99362" count="2"/>
  <size from="636145" to="1920017" total="2556162" count="2"/>
  <unsorted from="38417" to="38417" total="38417" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="182" size="2850677"/>
<system type="current" size="68222976"/>
<system type="max" size="68222976"/>
<aspace type="total" size="68222976"/>
<aspace type="mprotect" size="68222976"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="81" to="81" total="405" count="5"/>
  <size from="97" to="97" total="1067" count="11"/>
  <size from="113" to="113" total="565" count="5"/>
  <size from="129" to="129" total="1290" count="10"/>
  <size from="145" to="145" total="435" count="3"/>
  <size from="161" to="161" total="805" count="5"/>
  <size from="177" to="177" total="2478" count="14"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1281" to="1281" total="1281" count="1"/>
  <size from="1457" to="1457" total="1457" count="1"/>
  <size from="2097" to="2097" total="2097" count="1"/>
  <size from="3777" to="3777" total="3777" count="1"/>
  <size from="4129" to="4129" total="4129" count="1"/>
  <size from="5761" to="5761" total="5761" count="1"/>
  <size from="25393" to="25393" total="25393" count="1"/>
  <size from="98305" to="98305" total="98305" count="1"/>
  <size from="458817" to="458817" total="458817" count="1"/>
  <unsorted from="241" to="241" total="241" count="1"/>
</sizes>
<total type="fast" count="3" size="176"/>
<total type="rest" count="73" size="613112"/>
<system type="current" size="16855040"/>
<system type="max" size="16855040"/>
<aspace type="total" size="16855040"/>
<aspace type="mprotect" size="16855040"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="65" to="80" total="320" count="4"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="177" to="177" total="531" count="3"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="2081" to="2081" total="2081" count="1"/>
  <size from="8129" to="8129" total="8129" count="1"/>
  <size from="108561" to="131057" total="239618" count="2"/>
  <size from="295425" to="295425" total="295425" count="1"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="6" size="432"/>
<total type="rest" count="21" size="548996"/>
<system type="current" size="8437760"/>
<system type="max" size="8437760"/>
<aspace type="total" size="8437760"/>
<aspace type="mprotect" size="8437760"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="336" count="3"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="260" count="4"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="129" to="129" total="774" count="6"/>
  <unsorted from="321" to="321" total="321" count="1"/>
</sizes>
<total type="fast" count="6" size="512"/>
<total type="rest" count="22" size="61637"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="15" size="1120"/>
<total type="rest" count="298" size="4074422"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="93650944"/>
<system type="max" size="93650944"/>
<aspace type="total" size="93650944"/>
<aspace type="mprotect" size="93650944"/>
</malloc>
<!-- stream time 9.0 s: held 89.81 -> 91.00 MB, in use 85.82 -> 86.57 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1584" count="48"/>
  <size from="49" to="49" total="784" count="16"/>
  <size from="65" to="65" total="3055" count="47"/>
  <size from="81" to="81" total="1620" count="20"/>
  <size from="97" to="97" total="1455" count="15"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="209" to="209" total="627" count="3"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="433" to="433" total="866" count="2"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="657" to="657" total="657" count="1"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="881" to="881" total="2643" count="3"/>
  <size from="1073" to="1073" total="1073" count="1"/>
  <size from="1169" to="1169" total="1169" count="1"/>
  <size from="2129" to="2129" total="2129" count="1"/>
  <size from="44065" to="55297" total="99362" count="2"/>
  <size from="636145" to="1920017" total="2556162" count="2"/>
  <unsorted from="37393" to="37393" total="37393" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="171" size="2848026"/>
<system type="current" size="68222976"/>
<system type="max" size="68222976"/>
<aspace type="total" size="68222976"/>
<aspace type="mprotect" size="68222976"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="99" count="3"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="81" to="81" total="486" count="6"/>
  <size from="97" to="97" total="679" count="7"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="145" to="145" total="435" count="3"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="209" to="209" total="209" count="1"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="321" to="321" total="642" count="2"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="369" to="369" total="369" count="1"/>
  <size from="385" to="385" total="770" count="2"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="449" to="449" total="449" count="1"/>
  <size from="465" to="465" total="1395" count="3"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="529" to="529" total="1058" count="2"/>
  <size from="545" to="545" total="1090" count="2"/>
  <size from="657" to="657" total="657" count="1"/>
  <size from="737" to="737" total="737" count="1"/>
  <size from="817" to="817" total="817" count="1"/>
  <size from="1121" to="1121" total="1121" count="1"/>
  <size from="1569" to="1569" total="1569" count="1"/>
  <size from="20033" to="20033" total="20033" count="1"/>
  <size from="49329" to="49329" total="49329" count="1"/>
  <size from="95489" to="95489" total="95489" count="1"/>
  <size from="114705" to="114705" total="458820" count="4"/>
</sizes>
<total type="fast" count="3" size="176"/>
<total type="rest" count="66" size="642465"/>
<system type="current" size="18100224"/>
<system type="max" size="18100224"/>
<aspace type="total" size="18100224"/>
<aspace type="mprotect" size="18100224"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="17" to="32" total="64" count="2"/>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="49" total="245" count="5"/>
  <size from="81" to="81" total="243" count="3"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="1313" to="1313" total="1313" count="1"/>
  <size from="2081" to="2081" total="2081" count="1"/>
  <size from="2353" to="2353" total="2353" count="1"/>
  <size from="262145" to="262145" total="262145" count="1"/>
  <size from="557585" to="557585" total="557585" count="1"/>
  <unsorted from="33" to="239649" total="251926" count="6"/>
</sizes>
<total type="fast" count="4" size="160"/>
<total type="rest" count="26" size="1080537"/>
<system type="current" size="8962048"/>
<system type="max" size="8962048"/>
<aspace type="total" size="8962048"/>
<aspace type="mprotect" size="8962048"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="113" to="128" total="1280" count="10"/>
  <size from="33" to="33" total="66" count="2"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="650" count="10"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="1089" to="1089" total="1089" count="1"/>
  <unsorted from="257" to="321" total="578" count="2"/>
</sizes>
<total type="fast" count="18" size="2016"/>
<total type="rest" count="26" size="62825"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="25" size="2352"/>
<total type="rest" count="289" size="4633853"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="95420416"/>
<system type="max" size="95420416"/>
<aspace type="total" size="95420416"/>
<aspace type="mprotect" size="95420416"/>
</malloc>
<!-- stream time 11.0 s: held 91.00 -> 92.25 MB, in use 86.58 -> 87.34 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1518" count="46"/>
  <size from="49" to="49" total="980" count="20"/>
  <size from="65" to="65" total="3315" count="51"/>
  <size from="81" to="81" total="1863" count="23"/>
  <size from="97" to="97" total="1552" count="16"/>
  <size from="113" to="113" total="565" count="5"/>
  <size from="129" to="129" total="774" count="6"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="289" to="289" total="578" count="2"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="1137" to="1137" total="1137" count="1"/>
  <size from="24897" to="24897" total="24897" count="1"/>
  <size from="44065" to="55297" total="99362" count="2"/>
  <size from="636145" to="1920017" total="2556162" count="2"/>
  <unsorted from="2337" to="2337" total="2337" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="179" size="2829938"/>
<system type="current" size="68222976"/>
<system type="max" size="68222976"/>
<aspace type="total" size="68222976"/>
<aspace type="mprotect" size="68222976"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="429" count="13"/>
  <size from="49" to="49" total="196" count="4"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="81" to="81" total="891" count="11"/>
  <size from="97" to="97" total="776" count="8"/>
  <size from="113" to="113" total="904" count="8"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="145" to="145" total="870" count="6"/>
  <size from="1121" to="1121" total="3363" count="3"/>
  <size from="1297" to="1297" total="1297" count="1"/>
  <size from="1377" to="1393" total="4163" count="3"/>
  <size from="1569" to="1569" total="1569" count="1"/>
  <size from="1777" to="1777" total="1777" count="1"/>
  <size from="2081" to="2081" total="2081" count="1"/>
  <size from="2897" to="2897" total="2897" count="1"/>
  <size from="5297" to="5297" total="5297" count="1"/>
  <size from="16817" to="20033" total="36850" count="2"/>
  <size from="49329" to="49329" total="49329" count="1"/>
  <size from="95489" to="95489" total="95489" count="1"/>
  <size from="573521" to="573521" total="573521" count="1"/>
  <unsorted from="193" to="193" total="193" count="1"/>
</sizes>
<total type="fast" count="3" size="176"/>
<total type="rest" count="74" size="785721"/>
<system type="current" size="19410944"/>
<system type="max" size="19410944"/>
<aspace type="total" size="19410944"/>
<aspace type="mprotect" size="19410944"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="81" to="81" total="405" count="5"/>
  <size from="97" to="97" total="291" count="3"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="435" count="3"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="772" count="4"/>
  <size from="209" to="209" total="209" count="1"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="577" to="577" total="577" count="1"/>
  <size from="236897" to="236897" total="236897" count="1"/>
  <size from="262145" to="394353" total="656498" count="2"/>
  <size from="557585" to="557585" total="557585" count="1"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="1" size="48"/>
<total type="rest" count="37" size="1457876"/>
<system type="current" size="8962048"/>
<system type="max" size="8962048"/>
<aspace type="total" size="8962048"/>
<aspace type="mprotect" size="8962048"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="10864" count="97"/>
  <size from="33" to="33" total="99" count="3"/>
  <size from="49" to="49" total="833" count="17"/>
  <size from="65" to="65" total="650" count="10"/>
  <size from="97" to="97" total="291" count="3"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="129" count="1"/>
  <unsorted from="385" to="385" total="385" count="1"/>
</sizes>
<total type="fast" count="100" size="11040"/>
<total type="rest" count="38" size="59957"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="104" size="11264"/>
<total type="rest" count="328" size="5133492"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="96731136"/>
<system type="max" size="96731136"/>
<aspace type="total" size="96731136"/>
<aspace type="mprotect" size="96731136"/>
</malloc>
