<!-- stream time 2.0 s: held 90.48 -> 91.88 MB, in use 76.65 -> 77.55 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1584" count="48"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="2860" count="44"/>
  <size from="81" to="81" total="972" count="12"/>
  <size from="97" to="97" total="1067" count="11"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="289" to="289" total="289" count="1"/>
  <size from="321" to="321" total="963" count="3"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="561" to="561" total="1122" count="2"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1393" to="1393" total="1393" count="1"/>
  <size from="1537" to="1537" total="1537" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="7217" to="7217" total="7217" count="1"/>
  <size from="9057" to="9057" total="9057" count="1"/>
  <size from="11089" to="11089" total="11089" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="46097" to="55313" total="150579" count="3"/>
  <size from="81313" to="81313" total="81313" count="1"/>
  <size from="338705" to="338705" total="338705" count="1"/>
  <size from="557489" to="557489" total="557489" count="1"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="150" size="1349461"/>
<system type="current" size="75472896"/>
<system type="max" size="75472896"/>
<aspace type="total" size="75472896"/>
<aspace type="mprotect" size="75472896"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="32753" to="32753" total="32753" count="1"/>
  <size from="33985" to="35649" total="69634" count="2"/>
  <size from="41105" to="55313" total="147635" count="3"/>
  <size from="67281" to="92177" total="247395" count="3"/>
  <size from="112385" to="117537" total="229922" count="2"/>
  <size from="247473" to="256785" total="504258" count="2"/>
  <size from="442385" to="442417" total="1769604" count="4"/>
  <unsorted from="27905" to="27905" total="27905" count="1"/>
</sizes>
<total type="fast" count="3" size="160"/>
<total type="rest" count="29" size="3792684"/>
<system type="current" size="9531392"/>
<system type="max" size="9531392"/>
<aspace type="total" size="9531392"/>
<aspace type="mprotect" size="9531392"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="17" to="32" total="32" count="1"/>
  <size from="33" to="48" total="288" count="6"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="6929" to="6929" total="6929" count="1"/>
  <size from="20369" to="20369" total="20369" count="1"/>
  <size from="30689" to="31313" total="62002" count="2"/>
  <size from="60481" to="60481" total="60481" count="1"/>
  <size from="99473" to="115921" total="215394" count="2"/>
  <size from="200017" to="200017" total="200017" count="1"/>
  <size from="326417" to="523441" total="2978471" count="7"/>
  <size from="524305" to="1513553" total="4834919" count="7"/>
  <unsorted from="21185" to="21185" total="21185" count="1"/>
</sizes>
<total type="fast" count="9" size="448"/>
<total type="rest" count="31" size="9802878"/>
<system type="current" size="11206656"/>
<system type="max" size="11206656"/>
<aspace type="total" size="11206656"/>
<aspace type="mprotect" size="11206656"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="192" count="4"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="112" count="1"/>
  <size from="49" to="49" total="294" count="6"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <unsorted from="289" to="289" total="289" count="1"/>
</sizes>
<total type="fast" count="7" size="432"/>
<total type="rest" count="10" size="78073"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="19" size="1040"/>
<total type="rest" count="220" size="15023096"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="96346112"/>
<system type="max" size="96346112"/>
<aspace type="total" size="96346112"/>
<aspace type="mprotect" size="96346112"/>
</malloc>
<!-- stream time 5.0 s: held 91.88 -> 94.54 MB, in use 77.57 -> 79.43 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1584" count="48"/>
  <size from="49" to="49" total="588" count="12"/>
  <size from="65" to="65" total="2990" count="46"/>
  <size from="81" to="81" total="972" count="12"/>
  <size from="97" to="97" total="1164" count="12"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="321" to="321" total="963" count="3"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1537" to="1585" total="3122" count="2"/>
  <size from="2065" to="2065" total="2065" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="7217" to="7217" total="7217" count="1"/>
  <size from="11089" to="11089" total="11089" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="46097" to="59153" total="163699" count="3"/>
  <size from="81313" to="81313" total="81313" count="1"/>
  <size from="104593" to="104593" total="104593" count="1"/>
  <size from="784113" to="1920017" total="2704130" count="2"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="160" size="3606703"/>
<system type="current" size="75812864"/>
<system type="max" size="75812864"/>
<aspace type="total" size="75812864"/>
<aspace type="mprotect" size="75812864"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="585" count="9"/>
  <size from="81" to="81" total="1053" count="13"/>
  <size from="97" to="97" total="873" count="9"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="1161" count="9"/>
  <size from="145" to="145" total="580" count="4"/>
  <size from="161" to="161" total="1610" count="10"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="945" to="945" total="945" count="1"/>
  <size from="2577" to="2577" total="2577" count="1"/>
  <size from="26257" to="26257" total="26257" count="1"/>
  <size from="30545" to="32721" total="63266" count="2"/>
  <size from="33249" to="35649" total="68898" count="2"/>
  <size from="40977" to="57313" total="204820" count="4"/>
  <size from="67281" to="94225" total="253683" count="3"/>
  <size from="106817" to="121617" total="335571" count="3"/>
  <size from="135121" to="135121" total="135121" count="1"/>
  <size from="247537" to="247537" total="247537" count="1"/>
  <size from="348129" to="442417" total="1675348" count="4"/>
  <unsorted from="257" to="257" total="257" count="1"/>
</sizes>
<total type="fast" count="3" size="160"/>
<total type="rest" count="90" size="3783801"/>
<system type="current" size="9531392"/>
<system type="max" size="9531392"/>
<aspace type="total" size="9531392"/>
<aspace type="mprotect" size="9531392"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="129" to="129" total="387" count="3"/>
  <size from="161" to="161" total="1610" count="10"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="609" to="609" total="609" count="1"/>
  <size from="641" to="641" total="641" count="1"/>
  <size from="1297" to="1297" total="1297" count="1"/>
  <size from="58353" to="58353" total="58353" count="1"/>
  <size from="99473" to="99473" total="99473" count="1"/>
  <size from="200017" to="211425" total="411442" count="2"/>
  <size from="441697" to="523745" total="3258423" count="7"/>
  <size from="557585" to="1513553" total="4310614" count="6"/>
  <unsorted from="81" to="230897" total="235123" count="3"/>
</sizes>
<total type="fast" count="4" size="288"/>
<total type="rest" count="43" size="8382250"/>
<system type="current" size="13647872"/>
<system type="max" size="13647872"/>
<aspace type="total" size="13647872"/>
<aspace type="mprotect" size="13647872"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="129" to="129" total="387" count="3"/>
  <size from="161" to="161" total="322" count="2"/>
  <unsorted from="209" to="321" total="530" count="2"/>
</sizes>
<total type="fast" count="8" size="736"/>
<total type="rest" count="24" size="61111"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="15" size="1184"/>
<total type="rest" count="317" size="15833865"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="99127296"/>
<system type="max" size="99127296"/>
<aspace type="total" size="99127296"/>
<aspace type="mprotect" size="99127296"/>
</malloc>
<!-- stream time 6.0 s: held 94.54 -> 95.26 MB, in use 79.43 -> 79.45 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1485" count="45"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="3185" count="49"/>
  <size from="81" to="81" total="972" count="12"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="321" to="321" total="642" count="2"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1569" to="1585" total="3154" count="2"/>
  <size from="2065" to="2065" total="2065" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="7217" to="7217" total="7217" count="1"/>
  <size from="11089" to="11089" total="11089" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="46097" to="58449" total="156275" count="3"/>
  <size from="81313" to="81313" total="81313" count="1"/>
  <size from="336049" to="448065" total="784114" count="2"/>
  <size from="1583969" to="1583969" total="1583969" count="1"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="145" size="3604928"/>
<system type="current" size="75812864"/>
<system type="max" size="75812864"/>
<aspace type="total" size="75812864"/>
<aspace type="mprotect" size="75812864"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="650" count="10"/>
  <size from="81" to="81" total="1134" count="14"/>
  <size from="97" to="97" total="776" count="8"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="903" count="7"/>
  <size from="145" to="145" total="725" count="5"/>
  <size from="161" to="161" total="1449" count="9"/>
  <size from="177" to="177" total="531" count="3"/>
  <size from="14833" to="14833" total="14833" count="1"/>
  <size from="27697" to="27697" total="27697" count="1"/>
  <size from="32721" to="32721" total="32721" count="1"/>
  <size from="35649" to="35649" total="35649" count="1"/>
  <size from="40977" to="55313" total="147507" count="3"/>
  <size from="67281" to="94225" total="341572" count="4"/>
  <size from="106817" to="107137" total="213954" count="2"/>
  <size from="247601" to="256785" total="504386" count="2"/>
  <size from="348129" to="442417" total="1675348" count="4"/>
  <unsorted from="3473" to="3473" total="3473" count="1"/>
</sizes>
<total type="fast" count="2" size="112"/>
<total type="rest" count="86" size="3766517"/>
<system type="current" size="9531392"/>
<system type="max" size="9531392"/>
<aspace type="total" size="9531392"/>
<aspace type="mprotect" size="9531392"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="144" count="3"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="49" to="49" total="196" count="4"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="161" to="161" total="1127" count="7"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="913" to="913" total="913" count="1"/>
  <size from="1105" to="1105" total="1105" count="1"/>
  <size from="1297" to="1297" total="1297" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="4145" to="4145" total="4145" count="1"/>
  <size from="441697" to="523745" total="3177367" count="7"/>
  <size from="557585" to="566577" total="2797061" count="5"/>
  <unsorted from="33" to="1513553" total="2389290" count="10"/>
</sizes>
<total type="fast" count="4" size="208"/>
<total type="rest" count="49" size="9138448"/>
<system type="current" size="14405632"/>
<system type="max" size="14405632"/>
<aspace type="total" size="14405632"/>
<aspace type="mprotect" size="14405632"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="49" to="49" total="441" count="9"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="129" to="129" total="774" count="6"/>
  <size from="161" to="161" total="322" count="2"/>
  <size from="177" to="177" total="531" count="3"/>
  <size from="321" to="321" total="642" count="2"/>
  <size from="577" to="577" total="577" count="1"/>
  <size from="769" to="769" total="1538" count="2"/>
  <size from="961" to="961" total="961" count="1"/>
  <unsorted from="209" to="321" total="530" count="2"/>
</sizes>
<total type="fast" count="8" size="736"/>
<total type="rest" count="37" size="65476"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="14" size="1056"/>
<total type="rest" count="317" size="16575369"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="99885056"/>
<system type="max" size="99885056"/>
<aspace type="total" size="99885056"/>
<aspace type="mprotect" size="99885056"/>
</malloc>
<!-- stream time 8.0 s: held 95.26 -> 97.66 MB, in use 79.45 -> 79.45 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1452" count="44"/>
  <size from="49" to="49" total="490" count="10"/>
  <size from="65" to="65" total="2925" count="45"/>
  <size from="81" to="81" total="972" count="12"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1585" to="1585" total="1585" count="1"/>
  <size from="2497" to="2497" total="2497" count="1"/>
  <size from="2609" to="2609" total="2609" count="1"/>
  <size from="5185" to="5185" total="5185" count="1"/>
  <size from="6225" to="6225" total="6225" count="1"/>
  <size from="11089" to="11089" total="11089" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="46097" to="58449" total="156275" count="3"/>
  <size from="81313" to="81313" total="81313" count="1"/>
  <size from="224033" to="224033" total="448066" count="2"/>
  <size from="1808001" to="1808001" total="1808001" count="1"/>
  <unsorted from="49" to="49" total="49" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="138" size="3599833"/>
<system type="current" size="75812864"/>
<system type="max" size="75812864"/>
<aspace type="total" size="75812864"/>
<aspace type="mprotect" size="75812864"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="66" count="2"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="260" count="4"/>
  <size from="81" to="81" total="810" count="10"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="645" count="5"/>
  <size from="145" to="145" total="1160" count="8"/>
  <size from="161" to="161" total="1449" count="9"/>
  <size from="177" to="177" total="531" count="3"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="257" to="257" total="257" count="1"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="993" to="993" total="993" count="1"/>
  <size from="1841" to="1841" total="1841" count="1"/>
  <size from="28689" to="32721" total="61410" count="2"/>
  <size from="35649" to="35649" total="35649" count="1"/>
  <size from="40977" to="55313" total="147507" count="3"/>
  <size from="67281" to="92177" total="247395" count="3"/>
  <size from="106593" to="107137" total="213730" count="2"/>
  <size from="247601" to="256817" total="504418" count="2"/>
  <size from="442385" to="442417" total="1769636" count="4"/>
  <unsorted from="97" to="97" total="97" count="1"/>
</sizes>
<total type="fast" count="3" size="160"/>
<total type="rest" count="79" size="5632254"/>
<system type="current" size="11411456"/>
<system type="max" size="11411456"/>
<aspace type="total" size="11411456"/>
<aspace type="mprotect" size="11411456"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="161" to="161" total="966" count="6"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="225" to="225" total="225" count="1"/>
  <size from="545" to="545" total="1090" count="2"/>
  <size from="609" to="609" total="609" count="1"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="1105" to="1105" total="2210" count="2"/>
  <size from="1345" to="1377" total="2722" count="2"/>
  <size from="1537" to="1537" total="1537" count="1"/>
  <size from="1905" to="1905" total="1905" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="3313" to="3313" total="3313" count="1"/>
  <size from="5617" to="5617" total="5617" count="1"/>
  <size from="24993" to="24993" total="24993" count="1"/>
  <size from="94545" to="94545" total="94545" count="1"/>
  <size from="99617" to="99617" total="99617" count="1"/>
  <size from="200017" to="200017" total="200017" count="1"/>
  <size from="341985" to="524241" total="3601592" count="8"/>
  <size from="557585" to="1513553" total="4310614" count="6"/>
  <unsorted from="32897" to="32897" total="32897" count="1"/>
</sizes>
<total type="fast" count="2" size="128"/>
<total type="rest" count="49" size="9793392"/>
<system type="current" size="15048704"/>
<system type="max" size="15048704"/>
<aspace type="total" size="15048704"/>
<aspace type="mprotect" size="15048704"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="260" count="4"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="961" to="961" total="961" count="1"/>
  <size from="1089" to="1089" total="2178" count="2"/>
  <unsorted from="321" to="369" total="690" count="2"/>
</sizes>
<total type="fast" count="8" size="736"/>
<total type="rest" count="28" size="64907"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="13" size="1024"/>
<total type="rest" count="294" size="19090386"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="102408192"/>
<system type="max" size="102408192"/>
<aspace type="total" size="102408192"/>
<aspace type="mprotect" size="102408192"/>
</malloc>
<!-- stream time 235.0 s: held 98.16 -> 99.99 MB, in use 79.84 -> 79.84 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1749" count="53"/>
  <size from="49" to="49" total="784" count="16"/>
  <size from="65" to="65" total="3510" count="54"/>
  <size from="81" to="81" total="1458" count="18"/>
  <size from="97" to="97" total="970" count="10"/>
  <size from="113" to="113" total="565" count="5"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="545" to="545" total="1090" count="2"/>
  <size from="577" to="577" total="1154" count="2"/>
  <size from="625" to="625" total="625" count="1"/>
  <size from="689" to="689" total="2067" count="3"/>
  <size from="705" to="705" total="705" count="1"/>
  <size from="721" to="721" total="721" count="1"/>
  <size from="753" to="753" total="753" count="1"/>
  <size from="801" to="801" total="801" count="1"/>
  <size from="817" to="817" total="1634" count="2"/>
  <size from="833" to="833" total="833" count="1"/>
  <size from="865" to="865" total="1730" count="2"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="945" to="945" total="945" count="1"/>
  <size from="1009" to="1009" total="1009" count="1"/>
  <size from="1041" to="1057" total="4180" count="4"/>
  <size from="1185" to="1185" total="1185" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <size from="1281" to="1281" total="1281" count="1"/>
  <size from="1361" to="1361" total="1361" count="1"/>
  <size from="1409" to="1409" total="1409" count="1"/>
  <size from="1473" to="1473" total="1473" count="1"/>
  <size from="1537" to="1537" total="4611" count="3"/>
  <size from="1649" to="1649" total="1649" count="1"/>
  <size from="1681" to="1697" total="3378" count="2"/>
  <size from="1809" to="1841" total="3650" count="2"/>
  <size from="1969" to="1969" total="1969" count="1"/>
  <size from="2433" to="2433" total="2433" count="1"/>
  <size from="2977" to="2977" total="2977" count="1"/>
  <size from="3137" to="3137" total="3137" count="1"/>
  <size from="51729" to="56897" total="108626" count="2"/>
  <size from="80673" to="80673" total="80673" count="1"/>
  <size from="107745" to="112017" total="555813" count="5"/>
  <size from="1695985" to="1695985" total="1695985" count="1"/>
  <unsorted from="3089" to="3089" total="3089" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="212" size="3535763"/>
<system type="current" size="75812864"/>
<system type="max" size="75812864"/>
<aspace type="total" size="75812864"/>
<aspace type="mprotect" size="75812864"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="192" count="4"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="528" count="16"/>
  <size from="49" to="49" total="931" count="19"/>
  <size from="65" to="65" total="975" count="15"/>
  <size from="81" to="81" total="405" count="5"/>
  <size from="97" to="97" total="679" count="7"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="257" to="257" total="514" count="2"/>
  <size from="273" to="273" total="1911" count="7"/>
  <size from="289" to="289" total="289" count="1"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="369" to="369" total="369" count="1"/>
  <size from="385" to="385" total="1925" count="5"/>
  <size from="449" to="449" total="449" count="1"/>
  <size from="865" to="865" total="865" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="945" to="945" total="945" count="1"/>
  <size from="1025" to="1025" total="1025" count="1"/>
  <size from="1089" to="1137" total="3315" count="3"/>
  <size from="1185" to="1185" total="1185" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <size from="1649" to="1649" total="1649" count="1"/>
  <size from="2481" to="2481" total="2481" count="1"/>
  <size from="4113" to="4113" total="8226" count="2"/>
  <size from="8225" to="8225" total="8225" count="1"/>
  <size from="13249" to="13249" total="13249" count="1"/>
  <size from="16721" to="16721" total="16721" count="1"/>
  <size from="36897" to="36897" total="36897" count="1"/>
  <size from="41009" to="59777" total="247413" count="5"/>
  <size from="92177" to="92177" total="92177" count="1"/>
  <size from="102513" to="123089" total="666310" count="6"/>
  <size from="136481" to="136481" total="136481" count="1"/>
  <size from="208801" to="255377" total="464178" count="2"/>
  <size from="272577" to="442465" total="1157427" count="3"/>
  <size from="1880033" to="1880033" total="1880033" count="1"/>
</sizes>
<total type="fast" count="6" size="384"/>
<total type="rest" count="120" size="5513671"/>
<system type="current" size="11411456"/>
<system type="max" size="11411456"/>
<aspace type="total" size="11411456"/>
<aspace type="mprotect" size="11411456"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="33" total="495" count="15"/>
  <size from="49" to="49" total="588" count="12"/>
  <size from="65" to="65" total="390" count="6"/>
  <size from="81" to="81" total="729" count="9"/>
  <size from="97" to="97" total="873" count="9"/>
  <size from="113" to="113" total="1130" count="10"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="145" to="145" total="580" count="4"/>
  <size from="449" to="449" total="449" count="1"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="3761" to="3761" total="3761" count="1"/>
  <size from="37249" to="37249" total="37249" count="1"/>
  <size from="57281" to="59841" total="117122" count="2"/>
  <size from="184401" to="218129" total="617779" count="3"/>
  <size from="440481" to="524241" total="2811830" count="6"/>
  <size from="557585" to="566657" total="2797157" count="5"/>
  <unsorted from="33" to="1920017" total="5651259" count="11"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="101" size="12043172"/>
<system type="current" size="17485824"/>
<system type="max" size="17485824"/>
<aspace type="total" size="17485824"/>
<aspace type="mprotect" size="17485824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="3584" count="32"/>
  <size from="113" to="128" total="1024" count="8"/>
  <size from="33" to="33" total="858" count="26"/>
  <size from="49" to="49" total="735" count="15"/>
  <size from="65" to="65" total="520" count="8"/>
  <size from="81" to="81" total="405" count="5"/>
  <size from="97" to="97" total="485" count="5"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="209" to="209" total="836" count="4"/>
  <size from="257" to="257" total="257" count="1"/>
  <size from="353" to="353" total="706" count="2"/>
  <size from="385" to="385" total="770" count="2"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="465" to="465" total="930" count="2"/>
  <size from="481" to="481" total="1443" count="3"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="625" to="625" total="625" count="1"/>
  <size from="641" to="641" total="1282" count="2"/>
  <size from="673" to="673" total="673" count="1"/>
  <size from="785" to="785" total="785" count="1"/>
  <size from="801" to="801" total="801" count="1"/>
  <size from="1089" to="1089" total="1089" count="1"/>
  <unsorted from="33" to="833" total="2570" count="10"/>
</sizes>
<total type="fast" count="43" size="4784"/>
<total type="rest" count="96" size="25631"/>
<system type="current" size="139264"/>
<system type="max" size="139264"/>
<aspace type="total" size="139264"/>
<aspace type="mprotect" size="139264"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="49" size="5168"/>
<total type="rest" count="529" size="21118237"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="104849408"/>
<system type="max" size="104849408"/>
<aspace type="total" size="104849408"/>
<aspace type="mprotect" size="104849408"/>
</malloc>
<!-- stream time 839.0 s: held 100.02 -> 100.55 MB, in use 79.98 -> 79.98 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1980" count="60"/>
  <size from="49" to="49" total="784" count="16"/>
  <size from="65" to="65" total="3380" count="52"/>
  <size from="81" to="81" total="1620" count="20"/>
  <size from="97" to="97" total="1358" count="14"/>
  <size from="113" to="113" total="2260" count="20"/>
  <size from="129" to="129" total="645" count="5"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="1041" to="1057" total="6262" count="6"/>
  <size from="1089" to="1089" total="1089" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <size from="1649" to="1649" total="1649" count="1"/>
  <size from="1681" to="1681" total="1681" count="1"/>
  <size from="1937" to="1937" total="1937" count="1"/>
  <size from="10529" to="10529" total="10529" count="1"/>
  <size from="35937" to="35937" total="35937" count="1"/>
  <size from="56897" to="56897" total="56897" count="1"/>
  <size from="80673" to="80673" total="80673" count="1"/>
  <size from="107745" to="112017" total="443796" count="4"/>
  <size from="222497" to="222497" total="222497" count="1"/>
  <size from="1583969" to="1583969" total="1583969" count="1"/>
  <unsorted from="2145" to="2145" total="2145" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="213" size="3493508"/>
<system type="current" size="75812864"/>
<system type="max" size="75812864"/>
<aspace type="total" size="75812864"/>
<aspace type="mprotect" size="75812864"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="660" count="20"/>
  <size from="49" to="49" total="490" count="10"/>
  <size from="65" to="65" total="715" count="11"/>
  <size from="81" to="81" total="567" count="7"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="113" to="113" total="791" count="7"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="193" to="193" total="1351" count="7"/>
  <size from="209" to="209" total="418" count="2"/>
  <size from="225" to="225" total="225" count="1"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="257" to="257" total="514" count="2"/>
  <size from="273" to="273" total="1092" count="4"/>
  <size from="289" to="289" total="289" count="1"/>
  <size from="305" to="305" total="610" count="2"/>
  <size from="321" to="321" total="1605" count="5"/>
  <size from="337" to="337" total="1348" count="4"/>
  <size from="369" to="369" total="738" count="2"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="433" to="433" total="1299" count="3"/>
  <size from="465" to="465" total="2325" count="5"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="625" to="625" total="1250" count="2"/>
  <size from="641" to="641" total="1923" count="3"/>
  <size from="673" to="673" total="673" count="1"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="705" to="705" total="705" count="1"/>
  <size from="721" to="721" total="721" count="1"/>
  <size from="849" to="849" total="849" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1089" to="1089" total="1089" count="1"/>
  <size from="1217" to="1265" total="6181" count="5"/>
  <size from="1521" to="1521" total="1521" count="1"/>
  <size from="1585" to="1585" total="1585" count="1"/>
  <size from="1633" to="1633" total="1633" count="1"/>
  <size from="2081" to="2081" total="2081" count="1"/>
  <size from="2497" to="2497" total="2497" count="1"/>
  <size from="4113" to="4113" total="4113" count="1"/>
  <size from="5409" to="5409" total="5409" count="1"/>
  <size from="5889" to="5889" total="5889" count="1"/>
  <size from="11569" to="12081" total="23650" count="2"/>
  <size from="13825" to="15425" total="59172" count="4"/>
  <size from="30849" to="30849" total="30849" count="1"/>
  <size from="41009" to="60321" total="156643" count="3"/>
  <size from="90673" to="90673" total="90673" count="1"/>
  <size from="103889" to="119585" total="551365" count="5"/>
  <size from="192593" to="255377" total="906532" count="4"/>
  <size from="387825" to="442465" total="830290" count="2"/>
  <unsorted from="193" to="103265" total="123987" count="3"/>
</sizes>
<total type="fast" count="4" size="224"/>
<total type="rest" count="159" size="6031630"/>
<system type="current" size="11968512"/>
<system type="max" size="11968512"/>
<aspace type="total" size="11968512"/>
<aspace type="mprotect" size="11968512"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="363" count="11"/>
  <size from="49" to="49" total="490" count="10"/>
  <size from="65" to="65" total="585" count="9"/>
  <size from="81" to="81" total="810" count="10"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="113" to="113" total="1017" count="9"/>
  <size from="129" to="129" total="1161" count="9"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="177" to="177" total="531" count="3"/>
  <size from="193" to="193" total="386" count="2"/>
  <size from="225" to="225" total="225" count="1"/>
  <size from="241" to="241" total="964" count="4"/>
  <size from="273" to="273" total="1092" count="4"/>
  <size from="289" to="289" total="289" count="1"/>
  <size from="321" to="321" total="642" count="2"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="385" to="385" total="770" count="2"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="449" to="449" total="449" count="1"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="721" to="721" total="721" count="1"/>
  <size from="753" to="753" total="753" count="1"/>
  <size from="1409" to="1409" total="1409" count="1"/>
  <size from="4049" to="4049" total="4049" count="1"/>
  <size from="4113" to="4513" total="12739" count="3"/>
  <size from="19297" to="19297" total="19297" count="1"/>
  <size from="28705" to="31777" total="60482" count="2"/>
  <size from="40577" to="40577" total="40577" count="1"/>
  <size from="57361" to="57361" total="57361" count="1"/>
  <size from="80593" to="80593" total="80593" count="1"/>
  <size from="116913" to="116913" total="116913" count="1"/>
  <size from="133585" to="133585" total="133585" count="1"/>
  <size from="200017" to="200017" total="200017" count="1"/>
  <size from="384337" to="524113" total="3161815" count="7"/>
  <size from="557585" to="1920017" total="6173687" count="7"/>
  <unsorted from="225" to="225" total="225" count="1"/>
</sizes>
<total type="fast" count="2" size="112"/>
<total type="rest" count="123" size="11998154"/>
<system type="current" size="17485824"/>
<system type="max" size="17485824"/>
<aspace type="total" size="17485824"/>
<aspace type="mprotect" size="17485824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="17" to="32" total="32" count="1"/>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="384" count="6"/>
  <size from="81" to="96" total="96" count="1"/>
  <size from="97" to="112" total="4928" count="44"/>
  <size from="113" to="128" total="7808" count="61"/>
  <size from="33" to="33" total="1023" count="31"/>
  <size from="49" to="49" total="931" count="19"/>
  <size from="65" to="65" total="1755" count="27"/>
  <size from="81" to="81" total="1701" count="21"/>
  <size from="97" to="97" total="291" count="3"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="161" to="161" total="805" count="5"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="209" to="209" total="1463" count="7"/>
  <size from="225" to="225" total="1125" count="5"/>
  <size from="241" to="241" total="964" count="4"/>
  <size from="257" to="257" total="257" count="1"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="385" to="385" total="770" count="2"/>
  <size from="401" to="401" total="802" count="2"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="449" to="449" total="898" count="2"/>
  <size from="481" to="481" total="962" count="2"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="593" to="593" total="593" count="1"/>
  <size from="625" to="625" total="625" count="1"/>
  <size from="641" to="641" total="641" count="1"/>
  <size from="705" to="705" total="705" count="1"/>
  <size from="801" to="801" total="801" count="1"/>
  <size from="1729" to="1729" total="1729" count="1"/>
  <unsorted from="33" to="353" total="1592" count="8"/>
</sizes>
<total type="fast" count="115" size="13344"/>
<total type="rest" count="157" size="30156"/>
<system type="current" size="167936"/>
<system type="max" size="167936"/>
<aspace type="total" size="167936"/>
<aspace type="mprotect" size="167936"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="121" size="13680"/>
<total type="rest" count="652" size="21553448"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="105435136"/>
<system type="max" size="105435136"/>
<aspace type="total" size="105435136"/>
<aspace type="mprotect" size="105435136"/>
</malloc>
